#pragma once
// Location-aware reading of YAML input files (maps, missions, parameters, drive configs): every
// check throws nav::Error "FILE:LINE:COL: error: what is wrong and what is expected" at the
// offending node, never a yaml-cpp message. Mappings are closed (unknown keys and keys given
// twice are errors); numbers are parsed strictly (no strings, NaN, infinity or overflow).

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::yamlio {

/// Parses YAML text; a syntax error becomes nav::Error at its location ("not valid YAML (...)").
YAML::Node parse(const std::string& text, const std::string& file_name);
/// Reads a whole file (nav::Error "FILE: error: cannot open: ..." when it cannot).
std::string read_file(const std::string& path);

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  /// Location of `node`; a null or unplaced node falls back to `fallback` (its key, say).
  SourceLocation at(const YAML::Node& node, const YAML::Node* fallback = nullptr) const;
  [[noreturn]] void fail(const SourceLocation& where, const std::string& message) const;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const;

  struct Entry {  ///< a mapping entry: the key node and the value node
    YAML::Node key;
    YAML::Node value;
  };

  /// `node` must be a mapping with only `allowed` keys (any keys when empty), none twice; its
  /// entries in file order.
  std::vector<Entry> mapping(const YAML::Node& node, const std::string& what,
                             std::initializer_list<const char*> allowed,
                             const YAML::Node* owner = nullptr) const;
  static const Entry* find(const std::vector<Entry>& entries, const char* key);
  const Entry& require(const std::vector<Entry>& entries, const char* key, const std::string& what,
                       const YAML::Node& owner, const std::string& expected) const;

  double number(const YAML::Node& node, const std::string& what,
                const YAML::Node* owner = nullptr) const;
  double positive(const YAML::Node& node, const std::string& what,
                  const YAML::Node* owner = nullptr) const;
  double non_negative(const YAML::Node& node, const std::string& what,
                      const YAML::Node* owner = nullptr) const;
  int integer(const YAML::Node& node, const std::string& what, int min, int max) const;
  bool boolean(const YAML::Node& node, const std::string& what) const;
  std::string string(const YAML::Node& node, const std::string& what,
                     const YAML::Node* owner = nullptr) const;
  /// One of `allowed`.
  std::string word(const YAML::Node& node, const std::string& what,
                   std::initializer_list<const char*> allowed) const;
  /// A sequence of exactly `count` numbers; `form` describes it for the message.
  std::vector<double> numbers(const YAML::Node& node, std::size_t count, const std::string& what,
                              const std::string& form, const YAML::Node* owner = nullptr) const;
  geometry::Vec2 point(const YAML::Node& node, const std::string& what,
                       const YAML::Node* owner = nullptr) const;

  static std::string text_of(const YAML::Node& node);
  static std::string join(std::initializer_list<const char*> words);

 private:
  std::string file_;
};

}  // namespace nav::yamlio
