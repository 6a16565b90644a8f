#include "nav/can/drive_config.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>
#include <vector>

#include "nav/core/error.hpp"

namespace nav::can {

const char* to_string(DriveProtocolKind kind) {
  switch (kind) {
    case DriveProtocolKind::odrive:
      return "odrive";
    case DriveProtocolKind::cia402:
      return "cia402";
  }
  return "?";
}

WheelScale make_wheel_scale(const WheelGeometry& g, int sign) {
  WheelScale s;
  s.mm_per_motor_rev = std::numbers::pi * g.diameter_mm / g.gear_ratio * (sign < 0 ? -1.0 : 1.0);
  return s;
}

double DriveConfig::odometry_period_s() const {
  return protocol == DriveProtocolKind::odrive ? odrive.encoder_period_s : cia402.pdo_period_s;
}
double DriveConfig::heartbeat_period_s() const {
  return protocol == DriveProtocolKind::odrive ? odrive.heartbeat_period_s
                                               : cia402.heartbeat_period_s;
}

namespace {

constexpr const char* kFormat = "tablenav-drives/1";

// Location-aware checks over one YAML document; every failure throws nav::Error at the node.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  SourceLocation at(const YAML::Node& node) const {
    const YAML::Mark m = node.Mark();
    if (m.line < 0) return {file_, 1, 1};
    return {file_, m.line + 1, m.column + 1};
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw Error(at(node), message);
  }

  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };

  std::vector<Entry> mapping(const YAML::Node& node, const std::string& what,
                             std::initializer_list<const char*> allowed) const {
    std::string keys;
    for (const char* a : allowed) keys += std::string(keys.empty() ? "" : ", ") + a;
    if (!node.IsMap()) fail(node, what + " must be a mapping with keys " + keys);
    std::vector<Entry> out;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) fail(key, what + " has a key that is not a plain name");
      bool known = false;
      for (const char* a : allowed) known = known || key.Scalar() == a;
      if (!known) {
        fail(key, "unknown key '" + key.Scalar() + "' in " + what + ": expected one of " + keys);
      }
      for (const Entry& e : out) {
        if (e.key.Scalar() == key.Scalar()) {
          fail(key, "duplicate key '" + key.Scalar() + "' in " + what);
        }
      }
      out.push_back({key, it->second});
    }
    return out;
  }

  static const Entry* find(const std::vector<Entry>& entries, const char* key) {
    for (const Entry& e : entries) {
      if (e.key.Scalar() == key) return &e;
    }
    return nullptr;
  }

  double number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar() || node.Tag() == "!") fail(node, what + " must be a number");
    const std::string& text = node.Scalar();
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (first != last && *first == '+') ++first;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last || first == last || !std::isfinite(v)) {
      fail(node, what + " must be a finite number, got '" + text + "'");
    }
    return v;
  }

  double positive(const YAML::Node& node, const std::string& what) const {
    const double v = number(node, what);
    if (!(v > 0.0)) fail(node, what + " must be positive, got " + node.Scalar());
    return v;
  }

  int integer(const YAML::Node& node, const std::string& what, int min, int max) const {
    if (!node.IsScalar() || node.Tag() == "!") fail(node, what + " must be a whole number");
    const std::string& text = node.Scalar();
    int v = 0;
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last || first == last) {
      fail(node, what + " must be a whole number, got '" + text + "'");
    }
    if (v < min || v > max) {
      fail(node, what + " must be between " + std::to_string(min) + " and " + std::to_string(max) +
                     ", got " + text);
    }
    return v;
  }

  std::string word(const YAML::Node& node, const std::string& what,
                   std::initializer_list<const char*> allowed) const {
    std::string words;
    for (const char* a : allowed) words += std::string(words.empty() ? "" : ", ") + a;
    if (!node.IsScalar()) fail(node, what + " must be one of " + words);
    for (const char* a : allowed) {
      if (node.Scalar() == a) return node.Scalar();
    }
    fail(node, what + " must be one of " + words + ", got '" + node.Scalar() + "'");
  }

 private:
  std::string file_;
};

void read_wheel(const Reader& r, const YAML::Node& node, WheelGeometry& g) {
  const auto entries = r.mapping(node, "wheel", {"diameter_mm", "circumference_mm", "gear_ratio"});
  const auto* d = Reader::find(entries, "diameter_mm");
  const auto* c = Reader::find(entries, "circumference_mm");
  if (d != nullptr && c != nullptr) {
    r.fail(c->key, "wheel gives both diameter_mm and circumference_mm: give one");
  }
  if (d == nullptr && c == nullptr) {
    r.fail(node, "wheel is missing diameter_mm (or circumference_mm)");
  }
  g.diameter_mm = d != nullptr ? r.positive(d->value, "wheel.diameter_mm")
                               : r.positive(c->value, "wheel.circumference_mm") / std::numbers::pi;
  if (const auto* e = Reader::find(entries, "gear_ratio")) {
    g.gear_ratio = r.positive(e->value, "wheel.gear_ratio");
  }
}

void read_drive(const Reader& r, const Reader::Entry& e, DriveProtocolKind protocol,
                WheelDriveConfig& out) {
  const std::string what = e.key.Scalar();
  const auto entries = r.mapping(e.value, what, {"node", "sign"});
  const auto* node = Reader::find(entries, "node");
  if (node == nullptr) r.fail(e.value, what + " is missing key 'node'");
  out.node = protocol == DriveProtocolKind::odrive ? r.integer(node->value, what + ".node", 0, 63)
                                                   : r.integer(node->value, what + ".node", 1, 127);
  if (const auto* s = Reader::find(entries, "sign")) {
    out.sign = r.integer(s->value, what + ".sign", -1, 1);
    if (out.sign == 0) r.fail(s->value, what + ".sign must be 1 or -1, got 0");
  }
}

DriveConfig read_config(const Reader& r, const YAML::Node& root) {
  const auto entries =
      r.mapping(root, "the drive configuration",
                {"format", "protocol", "wheel", "left", "right", "odrive", "cia402", "safety"});
  DriveConfig c;
  const auto* format = Reader::find(entries, "format");
  if (format == nullptr) r.fail(root, std::string("missing key 'format': expected ") + kFormat);
  if (!format->value.IsScalar() || format->value.Scalar() != kFormat) {
    r.fail(format->value, std::string("format must be ") + kFormat);
  }
  const auto* protocol = Reader::find(entries, "protocol");
  if (protocol == nullptr) r.fail(root, "missing key 'protocol': expected odrive or cia402");
  c.protocol = r.word(protocol->value, "protocol", {"odrive", "cia402"}) == "odrive"
                   ? DriveProtocolKind::odrive
                   : DriveProtocolKind::cia402;
  const auto* wheel = Reader::find(entries, "wheel");
  if (wheel == nullptr) r.fail(root, "missing key 'wheel': expected {diameter_mm, gear_ratio}");
  read_wheel(r, wheel->value, c.wheel);
  const char* sides[2] = {"left", "right"};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto* d = Reader::find(entries, sides[i]);
    if (d == nullptr)
      r.fail(root, std::string("missing key '") + sides[i] + "': expected {node, sign}");
    read_drive(r, *d, c.protocol, c.drives[i]);
  }
  if (c.drives[0].node == c.drives[1].node) {
    r.fail(Reader::find(entries, "right")->value,
           "left and right drives share node id " + std::to_string(c.drives[0].node));
  }
  if (const auto* o = Reader::find(entries, "odrive")) {
    const auto oe =
        r.mapping(o->value, "odrive",
                  {"encoder_period_s", "heartbeat_period_s", "input_mode", "enable_retry_s"});
    if (const auto* e = Reader::find(oe, "encoder_period_s")) {
      c.odrive.encoder_period_s = r.positive(e->value, "odrive.encoder_period_s");
    }
    if (const auto* e = Reader::find(oe, "heartbeat_period_s")) {
      c.odrive.heartbeat_period_s = r.positive(e->value, "odrive.heartbeat_period_s");
    }
    if (const auto* e = Reader::find(oe, "input_mode")) {
      c.odrive.input_mode =
          r.word(e->value, "odrive.input_mode", {"passthrough", "vel_ramp"}) == "vel_ramp"
              ? OdriveInputMode::vel_ramp
              : OdriveInputMode::passthrough;
    }
    if (const auto* e = Reader::find(oe, "enable_retry_s")) {
      c.odrive.enable_retry_s = r.positive(e->value, "odrive.enable_retry_s");
    }
  }
  if (const auto* o = Reader::find(entries, "cia402")) {
    const auto ce = r.mapping(o->value, "cia402",
                              {"velocity_units_per_rev_s", "position_units_per_rev", "pdo_period_s",
                               "heartbeat_period_s", "sdo_timeout_s", "sdo_retries"});
    const auto pos = [&](const char* key, double& field) {
      if (const auto* e = Reader::find(ce, key))
        field = r.positive(e->value, std::string("cia402.") + key);
    };
    pos("velocity_units_per_rev_s", c.cia402.velocity_units_per_rev_s);
    pos("position_units_per_rev", c.cia402.position_units_per_rev);
    pos("pdo_period_s", c.cia402.pdo_period_s);
    pos("heartbeat_period_s", c.cia402.heartbeat_period_s);
    pos("sdo_timeout_s", c.cia402.sdo_timeout_s);
    if (const auto* e = Reader::find(ce, "sdo_retries")) {
      c.cia402.sdo_retries = r.integer(e->value, "cia402.sdo_retries", 0, 20);
    }
    for (const char* key : {"pdo_period_s", "heartbeat_period_s"}) {
      const double v =
          std::string(key) == "pdo_period_s" ? c.cia402.pdo_period_s : c.cia402.heartbeat_period_s;
      if (v > 65.535 || v < 0.001) {
        r.fail(Reader::find(ce, key) != nullptr ? Reader::find(ce, key)->value : o->value,
               std::string("cia402.") + key + " must be 0.001..65.535 s (a 16-bit ms object)");
      }
    }
  }
  if (const auto* o = Reader::find(entries, "safety")) {
    const auto se = r.mapping(o->value, "safety",
                              {"stale_periods", "max_send_failures", "startup_zero_cycles",
                               "shutdown_zero_cycles", "enable_timeout_s"});
    if (const auto* e = Reader::find(se, "stale_periods")) {
      c.safety.stale_periods = r.positive(e->value, "safety.stale_periods");
    }
    if (const auto* e = Reader::find(se, "max_send_failures")) {
      c.safety.max_send_failures = r.integer(e->value, "safety.max_send_failures", 1, 1000);
    }
    if (const auto* e = Reader::find(se, "startup_zero_cycles")) {
      c.safety.startup_zero_cycles = r.integer(e->value, "safety.startup_zero_cycles", 1, 1000);
    }
    if (const auto* e = Reader::find(se, "shutdown_zero_cycles")) {
      c.safety.shutdown_zero_cycles = r.integer(e->value, "safety.shutdown_zero_cycles", 1, 1000);
    }
    if (const auto* e = Reader::find(se, "enable_timeout_s")) {
      c.safety.enable_timeout_s = r.positive(e->value, "safety.enable_timeout_s");
    }
  }
  return c;
}

}  // namespace

DriveConfig load_drive_config_string(const std::string& yaml_text, const std::string& file_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error(SourceLocation{file_name, e.mark.line + 1, e.mark.column + 1},
                "not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw Error(SourceLocation{file_name, 1, 1},
                std::string("empty drive configuration: expected format: ") + kFormat);
  }
  return read_config(Reader(file_name), root);
}

DriveConfig load_drive_config_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(SourceLocation{path, 0, 0}, "cannot open the drive configuration");
  std::stringstream text;
  text << in.rdbuf();
  return load_drive_config_string(text.str(), path);
}

}  // namespace nav::can
