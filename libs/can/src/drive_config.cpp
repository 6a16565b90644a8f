#include "nav/can/drive_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <vector>

#include "nav/can/signal_yaml.hpp"
#include "nav/core/error.hpp"
#include "nav/yamlio/reader.hpp"

namespace nav::can {

const char* to_string(DriveProtocolKind kind) {
  switch (kind) {
    case DriveProtocolKind::odrive:
      return "odrive";
    case DriveProtocolKind::cia402:
      return "cia402";
    case DriveProtocolKind::mapped:
      return "mapped";
  }
  return "?";
}

WheelScale make_wheel_scale(const WheelGeometry& g, int sign) {
  WheelScale s;
  s.mm_per_motor_rev = std::numbers::pi * g.diameter_mm / g.gear_ratio * (sign < 0 ? -1.0 : 1.0);
  return s;
}

double DriveConfig::odometry_period_s() const {
  switch (protocol) {
    case DriveProtocolKind::odrive:
      return odrive.encoder_period_s;
    case DriveProtocolKind::cia402:
      return cia402.pdo_period_s;
    case DriveProtocolKind::mapped:
      return std::max(mapped.wheels[0].velocity.period_s, mapped.wheels[1].velocity.period_s);
  }
  return 0.0;
}

double DriveConfig::heartbeat_period_s() const {
  switch (protocol) {
    case DriveProtocolKind::odrive:
      return odrive.heartbeat_period_s;
    case DriveProtocolKind::cia402:
      return cia402.heartbeat_period_s;
    case DriveProtocolKind::mapped: {
      double p = 0.0;
      for (const MappedWheelConfig& w : mapped.wheels) {
        // Without a heartbeat signal the feedback frames are the sign of life.
        p = std::max(p, w.heartbeat.present ? w.heartbeat.period_s : w.velocity.period_s);
      }
      return p;
    }
  }
  return 0.0;
}

double DriveConfig::odometry_stale_s() const {
  if (protocol == DriveProtocolKind::mapped) {
    double s = 0.0;
    for (const MappedWheelConfig& w : mapped.wheels) {
      s = std::max(s, w.velocity.stale_after_s > 0.0 ? w.velocity.stale_after_s
                                                     : safety.stale_periods * w.velocity.period_s);
    }
    return s;
  }
  return safety.stale_periods * odometry_period_s();
}

double DriveConfig::heartbeat_stale_s() const {
  if (protocol == DriveProtocolKind::mapped) {
    double s = 0.0;
    for (const MappedWheelConfig& w : mapped.wheels) {
      const SignalSpec& h = w.heartbeat.present ? w.heartbeat : w.velocity;
      s = std::max(s, h.stale_after_s > 0.0 ? h.stale_after_s : safety.stale_periods * h.period_s);
    }
    return s;
  }
  return safety.stale_periods * heartbeat_period_s();
}

namespace {

constexpr const char* kFormat = "tablenav-drives/1";

using yamlio::Reader;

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
  if (protocol == DriveProtocolKind::mapped) {
    // Mapped drives are addressed by their signals' ids; a node is accepted for reference.
    if (node != nullptr) out.node = r.integer(node->value, what + ".node", 0, 127);
  } else {
    if (node == nullptr) r.fail(e.value, what + " is missing key 'node'");
    out.node = protocol == DriveProtocolKind::odrive
                   ? r.integer(node->value, what + ".node", 0, 63)
                   : r.integer(node->value, what + ".node", 1, 127);
  }
  if (const auto* s = Reader::find(entries, "sign")) {
    out.sign = r.integer(s->value, what + ".sign", -1, 1);
    if (out.sign == 0) r.fail(s->value, what + ".sign must be 1 or -1, got 0");
  }
}

std::uint32_t can_id(const Reader& r, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar()) r.fail(node, what + " must be a CAN id (decimal or 0x hex)");
  const std::string& t = node.Scalar();
  const bool hex = t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
  const char* first = t.data() + (hex ? 2 : 0);
  const char* last = t.data() + t.size();
  std::uint32_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, hex ? 16 : 10);
  if (ec != std::errc() || ptr != last || first == last || v > kExtendedIdMask) {
    r.fail(node, what + " must be a CAN id 0..0x1FFFFFFF, got '" + t + "'");
  }
  return v;
}

SignalSpec read_signal(const Reader& r, const Reader::Entry& e, const std::string& what,
                       bool sent) {
  const auto entries = r.mapping(e.value, what,
                                 {"id", "extended", "dlc", "offset_bits", "bits", "type", "endian",
                                  "scale", "period_s", "stale_after_s"});
  SignalSpec s;
  s.present = true;
  const auto* id = Reader::find(entries, "id");
  if (id == nullptr) r.fail(e.value, what + " is missing key 'id'");
  s.id = can_id(r, id->value, what + ".id");
  s.extended = s.id > kStandardIdMask;
  if (const auto* x = Reader::find(entries, "extended")) {
    s.extended = r.word(x->value, what + ".extended", {"true", "false"}) == "true";
    if (!s.extended && s.id > kStandardIdMask) {
      r.fail(x->value, what + ".extended is false but the id needs 29 bits");
    }
  }
  if (const auto* x = Reader::find(entries, "dlc"))
    s.dlc = r.integer(x->value, what + ".dlc", 0, 8);
  read_signal_layout(r, e.value, entries, what, s);
  if (const auto* x = Reader::find(entries, "period_s")) {
    s.period_s = r.positive(x->value, what + ".period_s");
  }
  if (const auto* x = Reader::find(entries, "stale_after_s")) {
    if (sent) r.fail(x->key, what + ": stale_after_s applies to received signals only");
    s.stale_after_s = r.positive(x->value, what + ".stale_after_s");
  }
  return s;
}

bool overlaps(const SignalSpec& a, const SignalSpec& b) {
  return a.id == b.id && a.extended == b.extended && a.offset_bits < b.offset_bits + b.bits &&
         b.offset_bits < a.offset_bits + a.bits;
}

void read_mapped(const Reader& r, const YAML::Node& node, MappedConfig& out) {
  const auto sides = r.mapping(node, "mapped", {"left", "right"});
  const char* names[2] = {"left", "right"};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto* side = Reader::find(sides, names[i]);
    if (side == nullptr) r.fail(node, std::string("mapped is missing key '") + names[i] + "'");
    const std::string base = std::string("mapped.") + names[i];
    const auto sig =
        r.mapping(side->value, base, {"setpoint", "velocity", "position", "heartbeat", "fault"});
    MappedWheelConfig& w = out.wheels[i];
    const auto get = [&](const char* key, SignalSpec& spec, bool required, bool sent) {
      const auto* e = Reader::find(sig, key);
      if (e == nullptr) {
        if (required) r.fail(side->value, base + " is missing signal '" + key + "'");
        return;
      }
      spec = read_signal(r, *e, base + "." + key, sent);
    };
    get("setpoint", w.setpoint, true, true);
    get("velocity", w.velocity, true, false);
    get("position", w.position, false, false);
    get("heartbeat", w.heartbeat, false, false);
    get("fault", w.fault, false, false);
    if (w.velocity.period_s <= 0.0) {
      r.fail(Reader::find(sig, "velocity")->value,
             base + ".velocity needs period_s (how often the drive sends it)");
    }
    if (w.heartbeat.present && w.heartbeat.period_s <= 0.0) {
      r.fail(Reader::find(sig, "heartbeat")->value, base + ".heartbeat needs period_s");
    }
  }
  // Setpoints of both wheels may share a frame, but not bits, and the frame has one length.
  const SignalSpec& a = out.wheels[0].setpoint;
  const SignalSpec& b = out.wheels[1].setpoint;
  const YAML::Node right = Reader::find(sides, "right")->value;
  if (overlaps(a, b))
    r.fail(right, "mapped: the left and right setpoints overlap in frame " + std::to_string(a.id));
  if (a.id == b.id && a.extended == b.extended && a.dlc != b.dlc) {
    r.fail(right, "mapped: the left and right setpoints share a frame but give different dlc");
  }
}

DriveConfig read_config(const Reader& r, const YAML::Node& root) {
  const auto entries = r.mapping(
      root, "the drive configuration",
      {"format", "protocol", "wheel", "left", "right", "odrive", "cia402", "mapped", "safety"});
  DriveConfig c;
  const auto* format = Reader::find(entries, "format");
  if (format == nullptr) r.fail(root, std::string("missing key 'format': expected ") + kFormat);
  if (!format->value.IsScalar() || format->value.Scalar() != kFormat) {
    r.fail(format->value, std::string("format must be ") + kFormat);
  }
  const auto* protocol = Reader::find(entries, "protocol");
  if (protocol == nullptr) {
    r.fail(root, "missing key 'protocol': expected odrive, cia402 or mapped");
  }
  const std::string kind = r.word(protocol->value, "protocol", {"odrive", "cia402", "mapped"});
  c.protocol = kind == "odrive"   ? DriveProtocolKind::odrive
               : kind == "cia402" ? DriveProtocolKind::cia402
                                  : DriveProtocolKind::mapped;
  const bool mapped = c.protocol == DriveProtocolKind::mapped;
  const auto* wheel = Reader::find(entries, "wheel");
  if (wheel == nullptr && !mapped) {
    r.fail(root, "missing key 'wheel': expected {diameter_mm, gear_ratio}");
  }
  if (wheel != nullptr) read_wheel(r, wheel->value, c.wheel);
  const char* sides[2] = {"left", "right"};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto* d = Reader::find(entries, sides[i]);
    if (d == nullptr && mapped) continue;
    if (d == nullptr)
      r.fail(root, std::string("missing key '") + sides[i] + "': expected {node, sign}");
    read_drive(r, *d, c.protocol, c.drives[i]);
  }
  if (mapped) {
    const auto* m = Reader::find(entries, "mapped");
    if (m == nullptr) r.fail(root, "protocol mapped needs a 'mapped' section with left and right");
    read_mapped(r, m->value, c.mapped);
  } else if (Reader::find(entries, "mapped") != nullptr) {
    r.fail(Reader::find(entries, "mapped")->key, "a 'mapped' section needs protocol: mapped");
  }
  if (!mapped && c.drives[0].node == c.drives[1].node) {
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
    const auto ce = r.mapping(
        o->value, "cia402",
        {"velocity_units_per_rev_s", "position_units_per_rev", "pdo_period_s", "heartbeat_period_s",
         "sdo_timeout_s", "sdo_retries", "host_node", "heartbeat_consumer_s", "on_host_loss"});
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
    if (const auto* e = Reader::find(ce, "host_node")) {
      c.cia402.host_node = r.integer(e->value, "cia402.host_node", 1, 127);
      for (const auto& d : c.drives) {
        if (d.node == c.cia402.host_node) {
          r.fail(e->value, "cia402.host_node " + std::to_string(d.node) + " is a drive's node");
        }
      }
    }
    if (const auto* e = Reader::find(ce, "heartbeat_consumer_s")) {
      c.cia402.heartbeat_consumer_s = r.number(e->value, "cia402.heartbeat_consumer_s");
      const double v = c.cia402.heartbeat_consumer_s;
      if (!(v == 0.0 || (v >= 0.001 && v <= 65.535))) {
        r.fail(
            e->value,
            "cia402.heartbeat_consumer_s must be 0 (off) or 0.001..65.535 s (a 16-bit ms field)");
      }
    }
    if (const auto* e = Reader::find(ce, "on_host_loss")) {
      const std::string w = r.word(e->value, "cia402.on_host_loss",
                                   {"none", "fault", "disable_voltage", "quick_stop"});
      c.cia402.on_host_loss = w == "none" ? 0 : w == "fault" ? 1 : w == "disable_voltage" ? 2 : 3;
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
  const YAML::Node root = yamlio::parse(yaml_text, file_name);
  if (!root.IsDefined() || root.IsNull()) {
    throw Error(SourceLocation{file_name, 1, 1},
                std::string("empty drive configuration: expected format: ") + kFormat);
  }
  return read_config(Reader(file_name), root);
}

DriveConfig load_drive_config_file(const std::string& path) {
  return load_drive_config_string(yamlio::read_file(path), path);
}

drive::SupervisorLimits supervisor_limits(const DriveConfig& c) {
  drive::SupervisorLimits l;
  l.odometry_stale_s = c.odometry_stale_s();
  l.heartbeat_stale_s = c.heartbeat_stale_s();
  l.max_send_failures = c.safety.max_send_failures;
  l.startup_zero_cycles = c.safety.startup_zero_cycles;
  l.shutdown_zero_cycles = c.safety.shutdown_zero_cycles;
  l.enable_timeout_s = c.safety.enable_timeout_s;
  return l;
}

void read_signal_layout(const yamlio::Reader& r, const YAML::Node& at,
                        const std::vector<yamlio::Reader::Entry>& entries, const std::string& what,
                        SignalSpec& s) {
  using yamlio::Reader;
  if (const auto* x = Reader::find(entries, "offset_bits")) {
    s.offset_bits = r.integer(x->value, what + ".offset_bits", 0, 63);
  }
  if (const auto* x = Reader::find(entries, "type")) {
    const std::string t = r.word(x->value, what + ".type", {"unsigned", "signed", "float32"});
    s.type = t == "unsigned" ? SignalType::unsigned_int
             : t == "signed" ? SignalType::signed_int
                             : SignalType::float32;
  }
  if (s.type == SignalType::float32) s.bits = 32;
  if (const auto* x = Reader::find(entries, "bits")) {
    s.bits = r.integer(x->value, what + ".bits", 1, 32);
    if (s.type == SignalType::float32 && s.bits != 32)
      r.fail(x->value, what + ": float32 has 32 bits");
  }
  if (const auto* x = Reader::find(entries, "endian")) {
    s.big_endian = r.word(x->value, what + ".endian", {"little", "big"}) == "big";
  }
  if ((s.big_endian || s.type == SignalType::float32) &&
      (s.offset_bits % 8 != 0 || s.bits % 8 != 0)) {
    r.fail(at, what +
                   ": big-endian and float32 signals must be byte-aligned (offset_bits "
                   "and bits multiples of 8)");
  }
  if (s.offset_bits + s.bits > s.dlc * 8) {
    r.fail(at, what + ": bits " + std::to_string(s.offset_bits) + ".." +
                   std::to_string(s.offset_bits + s.bits - 1) + " do not fit in dlc " +
                   std::to_string(s.dlc));
  }
  if (const auto* x = Reader::find(entries, "scale")) {
    s.scale = r.number(x->value, what + ".scale");
    if (s.scale == 0.0) r.fail(x->value, what + ".scale must not be 0");
  }
}

}  // namespace nav::can
