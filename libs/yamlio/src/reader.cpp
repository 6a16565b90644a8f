#include "nav/yamlio/reader.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace nav::yamlio {

YAML::Node parse(const std::string& text, const std::string& file_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(
        SourceLocation{file_name, std::max(1, e.mark.line + 1), std::max(1, e.mark.column + 1)},
        "not valid YAML (" + e.msg + ")");
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(SourceLocation{path, 0, 0}, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(SourceLocation{path, 0, 0}, "cannot read the file");
  return text.str();
}

std::string Reader::join(std::initializer_list<const char*> words) {
  std::string out;
  for (const char* k : words) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

std::string Reader::text_of(const YAML::Node& node) {
  return node.IsScalar() ? node.Scalar() : std::string("?");
}

SourceLocation Reader::at(const YAML::Node& node, const YAML::Node* fallback) const {
  YAML::Mark m = node.Mark();
  if ((m.line < 0 || node.IsNull()) && fallback != nullptr) m = fallback->Mark();
  if (m.line < 0) return {file_, 1, 1};
  return {file_, m.line + 1, m.column + 1};
}

void Reader::fail(const SourceLocation& where, const std::string& message) const {
  throw Error(where, message);
}
void Reader::fail(const YAML::Node& node, const std::string& message) const {
  fail(at(node), message);
}

std::vector<Reader::Entry> Reader::mapping(const YAML::Node& node, const std::string& what,
                                           std::initializer_list<const char*> allowed,
                                           const YAML::Node* owner) const {
  if (!node.IsMap()) fail(at(node, owner), what + " must be a mapping with keys " + join(allowed));
  std::vector<Entry> out;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) fail(key, what + " has a key that is not a plain name");
    const std::string& name = key.Scalar();
    bool known = allowed.size() == 0;
    for (const char* a : allowed) known = known || name == a;
    if (!known) {
      fail(key, "unknown key '" + name + "' in " + what + ": expected one of " + join(allowed));
    }
    for (const Entry& e : out) {
      if (e.key.Scalar() == name) {
        fail(key, "duplicate key '" + name + "' in " + what + " (first at line " +
                      std::to_string(e.key.Mark().line + 1) + ")");
      }
    }
    out.push_back({key, it->second});
  }
  return out;
}

const Reader::Entry* Reader::find(const std::vector<Entry>& entries, const char* key) {
  for (const Entry& e : entries) {
    if (e.key.Scalar() == key) return &e;
  }
  return nullptr;
}

const Reader::Entry& Reader::require(const std::vector<Entry>& entries, const char* key,
                                     const std::string& what, const YAML::Node& owner,
                                     const std::string& expected) const {
  const Entry* e = find(entries, key);
  if (e == nullptr) fail(owner, what + " is missing key '" + key + "': expected " + expected);
  return *e;
}

double Reader::number(const YAML::Node& node, const std::string& what,
                      const YAML::Node* owner) const {
  if (!node.IsScalar()) fail(at(node, owner), what + " must be a number");
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") fail(node, what + " must be a number, got the string \"" + text + "\"");
  std::string lowered;
  for (char c : text) lowered += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* special :
       {".nan", "nan", ".inf", "+.inf", "-.inf", "inf", "+inf", "-inf", "infinity", "-infinity"}) {
    if (lowered == special) fail(node, what + " must be a finite number, got '" + text + "'");
  }
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    fail(node, what + " is out of range: '" + text + "' does not fit a double");
  }
  if (ec != std::errc() || ptr != last || first == last) {
    fail(node, what + " must be a number, got '" + text + "'");
  }
  if (!std::isfinite(value)) fail(node, what + " must be a finite number, got '" + text + "'");
  return value;
}

double Reader::positive(const YAML::Node& node, const std::string& what,
                        const YAML::Node* owner) const {
  const double v = number(node, what, owner);
  if (!(v > 0.0)) fail(node, what + " must be positive, got " + text_of(node));
  return v;
}

double Reader::non_negative(const YAML::Node& node, const std::string& what,
                            const YAML::Node* owner) const {
  const double v = number(node, what, owner);
  if (v < 0.0) fail(node, what + " must not be negative, got " + text_of(node));
  return v;
}

int Reader::integer(const YAML::Node& node, const std::string& what, int min, int max) const {
  if (!node.IsScalar() || node.Tag() == "!") fail(node, what + " must be a whole number");
  const std::string& text = node.Scalar();
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    fail(node, what + " must be a whole number, got '" + text + "'");
  }
  if (value < min || value > max) {
    fail(node, what + " must be between " + std::to_string(min) + " and " + std::to_string(max) +
                   ", got " + text);
  }
  return value;
}

bool Reader::boolean(const YAML::Node& node, const std::string& what) const {
  if (node.IsScalar() && node.Tag() != "!") {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  fail(node, what + " must be true or false, got '" + text_of(node) + "'");
}

std::string Reader::string(const YAML::Node& node, const std::string& what,
                           const YAML::Node* owner) const {
  if (!node.IsScalar() || node.Scalar().empty()) fail(at(node, owner), what + " must be a name");
  return node.Scalar();
}

std::string Reader::word(const YAML::Node& node, const std::string& what,
                         std::initializer_list<const char*> allowed) const {
  if (node.IsScalar()) {
    for (const char* a : allowed) {
      if (node.Scalar() == a) return a;
    }
  }
  fail(node, what + " must be one of " + join(allowed) + ", got '" + text_of(node) + "'");
}

std::vector<double> Reader::numbers(const YAML::Node& node, std::size_t count,
                                    const std::string& what, const std::string& form,
                                    const YAML::Node* owner) const {
  if (!node.IsSequence() || node.size() != count) fail(at(node, owner), what + " must be " + form);
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(number(node[i], what, &node));
  return out;
}

geometry::Vec2 Reader::point(const YAML::Node& node, const std::string& what,
                             const YAML::Node* owner) const {
  const auto v = numbers(node, 2, what, "a point [x_mm, y_mm]", owner);
  return {v[0], v[1]};
}

}  // namespace nav::yamlio
