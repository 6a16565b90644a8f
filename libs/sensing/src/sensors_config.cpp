#include "nav/sensing/sensors_config.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include "nav/can/signal_yaml.hpp"
#include "nav/core/error.hpp"
#include "nav/yamlio/reader.hpp"

namespace nav::sensing {

namespace {

constexpr const char* kFormat = "tablenav-sensors/1";

using yamlio::Reader;

std::uint32_t can_id(const Reader& r, const YAML::Node& node, const std::string& what) {
  if (!node.IsScalar()) r.fail(node, what + " must be a CAN id (decimal or 0x hex)");
  const std::string& t = node.Scalar();
  const bool hex = t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X');
  const char* first = t.data() + (hex ? 2 : 0);
  const char* last = t.data() + t.size();
  std::uint32_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, hex ? 16 : 10);
  if (ec != std::errc() || ptr != last || first == last || v > can::kExtendedIdMask) {
    r.fail(node, what + " must be a CAN id 0..0x1FFFFFFF, got '" + t + "'");
  }
  return v;
}

/// The frame-level keys every CAN source has.
struct FrameKeys {
  std::uint32_t id = 0;
  bool extended = false;
  int dlc = 8;
};

FrameKeys read_frame(const Reader& r, const std::vector<Reader::Entry>& entries,
                     const YAML::Node& node, const std::string& what) {
  FrameKeys f;
  const auto* id = Reader::find(entries, "id");
  if (id == nullptr) r.fail(node, what + " is missing key 'id'");
  f.id = can_id(r, id->value, what + ".id");
  f.extended = f.id > can::kStandardIdMask;
  if (const auto* x = Reader::find(entries, "extended")) {
    f.extended = r.boolean(x->value, what + ".extended");
    if (!f.extended && f.id > can::kStandardIdMask) {
      r.fail(x->value, what + ".extended is false but the id needs 29 bits");
    }
  }
  if (const auto* x = Reader::find(entries, "dlc"))
    f.dlc = r.integer(x->value, what + ".dlc", 1, 8);
  return f;
}

/// A signal of the frame: {offset_bits, bits, type, endian, scale}, as the mapped drives'.
can::SignalSpec read_signal(const Reader& r, const Reader::Entry& e, const FrameKeys& frame,
                            const std::string& what) {
  const auto entries = r.mapping(e.value, what, {"offset_bits", "bits", "type", "endian", "scale"});
  can::SignalSpec s;
  s.present = true;
  s.id = frame.id;
  s.extended = frame.extended;
  s.dlc = frame.dlc;
  can::read_signal_layout(r, e.value, entries, what, s);
  return s;
}

/// Signals of one frame must not share bits.
void check_overlaps(const Reader& r, const YAML::Node& node, const std::string& what,
                    std::initializer_list<std::pair<const char*, const can::SignalSpec*>> sigs) {
  for (auto a = sigs.begin(); a != sigs.end(); ++a) {
    for (auto b = a + 1; b != sigs.end(); ++b) {
      const can::SignalSpec& x = *a->second;
      const can::SignalSpec& y = *b->second;
      if (!x.present || !y.present) continue;
      if (x.offset_bits < y.offset_bits + y.bits && y.offset_bits < x.offset_bits + x.bits) {
        r.fail(node, what + ": signals '" + a->first + "' and '" + b->first + "' overlap");
      }
    }
  }
}

void read_udp(const Reader& r, const YAML::Node& node, UdpSourceConfig& u) {
  const auto entries = r.mapping(node, "udp", {"port", "host", "max_datagrams_per_cycle"});
  u.enabled = true;
  const auto* port = Reader::find(entries, "port");
  if (port == nullptr) r.fail(node, "udp is missing key 'port'");
  u.port = r.integer(port->value, "udp.port", 1, 65535);
  if (const auto* h = Reader::find(entries, "host")) {
    u.host = r.word(h->value, "udp.host", {"127.0.0.1", "localhost"});
    if (u.host == "localhost") u.host = "127.0.0.1";
  }
  if (const auto* m = Reader::find(entries, "max_datagrams_per_cycle")) {
    u.max_datagrams_per_cycle = r.integer(m->value, "udp.max_datagrams_per_cycle", 1, 256);
  }
}

void read_pose(const Reader& r, const YAML::Node& node, CanPoseSource& p) {
  const std::string what = "can.pose";
  const auto entries =
      r.mapping(node, what,
                {"id", "extended", "dlc", "x", "y", "theta", "sigma_xy", "sigma_theta", "age",
                 "sigma_xy_mm", "sigma_theta_rad", "latency_s"});
  const FrameKeys f = read_frame(r, entries, node, what);
  p.present = true;
  p.id = f.id;
  p.extended = f.extended;
  p.dlc = f.dlc;
  const auto sig = [&](const char* key, can::SignalSpec& s, bool required) {
    const auto* e = Reader::find(entries, key);
    if (e == nullptr) {
      if (required) r.fail(node, what + " is missing signal '" + key + "'");
      return;
    }
    s = read_signal(r, *e, f, what + "." + key);
  };
  sig("x", p.x, true);
  sig("y", p.y, true);
  sig("theta", p.theta, false);
  sig("sigma_xy", p.sigma_xy, false);
  sig("sigma_theta", p.sigma_theta, false);
  sig("age", p.age, false);
  const auto constant = [&](const char* key, const can::SignalSpec& s, double& out) {
    const auto* e = Reader::find(entries, key);
    if (e == nullptr) return false;
    if (s.present) {
      r.fail(e->key, what + " gives both a signal and the constant " + key + ": give one");
    }
    out = r.positive(e->value, what + "." + key);
    return true;
  };
  if (!constant("sigma_xy_mm", p.sigma_xy, p.sigma_xy_mm) && !p.sigma_xy.present) {
    r.fail(node, what + " needs a 'sigma_xy' signal or a constant 'sigma_xy_mm'");
  }
  const bool st = constant("sigma_theta_rad", p.sigma_theta, p.sigma_theta_rad);
  if (p.theta.present && !st && !p.sigma_theta.present) {
    r.fail(node, what + " has theta: it needs a 'sigma_theta' signal or 'sigma_theta_rad'");
  }
  if (!p.theta.present && (st || p.sigma_theta.present)) {
    r.fail(node, what + " gives a heading σ but no 'theta' signal");
  }
  if (const auto* e = Reader::find(entries, "latency_s")) {
    if (p.age.present) r.fail(e->key, what + " gives both an 'age' signal and latency_s");
    p.latency_s = r.non_negative(e->value, what + ".latency_s");
  }
  check_overlaps(r, node, what,
                 {{"x", &p.x},
                  {"y", &p.y},
                  {"theta", &p.theta},
                  {"sigma_xy", &p.sigma_xy},
                  {"sigma_theta", &p.sigma_theta},
                  {"age", &p.age}});
}

void read_robot(const Reader& r, const YAML::Node& node, const std::string& what,
                CanRobotSource& s) {
  const auto entries = r.mapping(node, what,
                                 {"id", "extended", "dlc", "x", "y", "radius", "vx", "vy",
                                  "robot_id", "valid", "age", "radius_mm", "latency_s"});
  const FrameKeys f = read_frame(r, entries, node, what);
  s.id = f.id;
  s.extended = f.extended;
  s.dlc = f.dlc;
  const auto sig = [&](const char* key, can::SignalSpec& out, bool required) {
    const auto* e = Reader::find(entries, key);
    if (e == nullptr) {
      if (required) r.fail(node, what + " is missing signal '" + key + "'");
      return;
    }
    out = read_signal(r, *e, f, what + "." + key);
  };
  sig("x", s.x, true);
  sig("y", s.y, true);
  sig("vx", s.vx, false);
  sig("vy", s.vy, false);
  sig("valid", s.valid, false);
  sig("age", s.age, false);
  if (s.vx.present != s.vy.present)
    r.fail(node, what + " gives one of vx, vy: give both or neither");
  const auto* radius = Reader::find(entries, "radius");
  const auto* radius_mm = Reader::find(entries, "radius_mm");
  if ((radius == nullptr) == (radius_mm == nullptr)) {
    r.fail(node, what + " needs exactly one of a 'radius' signal and a constant 'radius_mm'");
  }
  if (radius != nullptr) s.radius = read_signal(r, *radius, f, what + ".radius");
  if (radius_mm != nullptr) s.radius_mm = r.positive(radius_mm->value, what + ".radius_mm");
  if (const auto* id = Reader::find(entries, "robot_id")) {
    if (id->value.IsMap()) {
      s.robot_id = read_signal(r, *id, f, what + ".robot_id");
    } else {
      s.robot_id_constant = r.integer(id->value, what + ".robot_id", 0, 1000000);
    }
  }
  if (const auto* e = Reader::find(entries, "latency_s")) {
    if (s.age.present) r.fail(e->key, what + " gives both an 'age' signal and latency_s");
    s.latency_s = r.non_negative(e->value, what + ".latency_s");
  }
  check_overlaps(r, node, what,
                 {{"x", &s.x},
                  {"y", &s.y},
                  {"radius", &s.radius},
                  {"vx", &s.vx},
                  {"vy", &s.vy},
                  {"robot_id", &s.robot_id},
                  {"valid", &s.valid},
                  {"age", &s.age}});
}

void read_can(const Reader& r, const YAML::Node& node, SensorsConfig& c) {
  const auto entries = r.mapping(node, "can", {"pose", "robots"});
  if (entries.empty()) r.fail(node, "can needs 'pose' and/or 'robots'");
  if (const auto* p = Reader::find(entries, "pose")) read_pose(r, p->value, c.can_pose);
  if (const auto* rb = Reader::find(entries, "robots")) {
    if (!rb->value.IsSequence() || rb->value.size() == 0) {
      r.fail(rb->value, "can.robots must be a list of 1 to 4 frames");
    }
    if (rb->value.size() > kMaxRobots) {
      r.fail(rb->value, "can.robots has " + std::to_string(rb->value.size()) +
                            " frames: at most 4 (one per robot)");
    }
    for (std::size_t i = 0; i < rb->value.size(); ++i) {
      read_robot(r, rb->value[i], "can.robots[" + std::to_string(i) + "]", c.can_robots[i]);
    }
    c.can_robot_count = rb->value.size();
  }
  // Every source its own frame id: a frame is decoded by its id alone.
  std::vector<std::pair<std::uint32_t, bool>> ids;
  if (c.can_pose.present) ids.emplace_back(c.can_pose.id, c.can_pose.extended);
  for (std::size_t i = 0; i < c.can_robot_count; ++i) {
    const std::pair<std::uint32_t, bool> id{c.can_robots[i].id, c.can_robots[i].extended};
    for (const auto& other : ids) {
      if (other == id) {
        r.fail(Reader::find(entries, "robots")->value[i],
               "can.robots[" + std::to_string(i) + "] uses frame id " + std::to_string(id.first) +
                   " of another sensor frame");
      }
    }
    ids.push_back(id);
  }
}

void read_filter(const Reader& r, const YAML::Node& node, estimate::PoseFilterParams& p) {
  const auto entries = r.mapping(node, "pose_filter",
                                 {"wheel_variance_mm2_per_mm", "turn_variance_rad2_per_rad",
                                  "initial_sigma_xy_mm", "initial_sigma_theta_deg", "max_delay_s",
                                  "gate_probability", "localised_timeout_s", "relocalise_after"});
  const auto nn = [&](const char* key, double& out) {
    if (const auto* e = Reader::find(entries, key)) {
      out = r.non_negative(e->value, std::string("pose_filter.") + key);
    }
  };
  nn("wheel_variance_mm2_per_mm", p.wheel_variance_mm2_per_mm);
  nn("turn_variance_rad2_per_rad", p.turn_variance_rad2_per_rad);
  nn("initial_sigma_xy_mm", p.initial_sigma_xy_mm);
  if (const auto* e = Reader::find(entries, "initial_sigma_theta_deg")) {
    p.initial_sigma_theta_rad =
        r.non_negative(e->value, "pose_filter.initial_sigma_theta_deg") * M_PI / 180.0;
  }
  if (const auto* e = Reader::find(entries, "max_delay_s")) {
    p.max_delay_s = r.positive(e->value, "pose_filter.max_delay_s");
  }
  if (const auto* e = Reader::find(entries, "gate_probability")) {
    p.gate_probability = r.number(e->value, "pose_filter.gate_probability");
    if (!(p.gate_probability > 0.5 && p.gate_probability < 1.0)) {
      r.fail(e->value, "pose_filter.gate_probability must be in (0.5, 1), e.g. 0.99");
    }
  }
  if (const auto* e = Reader::find(entries, "localised_timeout_s")) {
    p.localised_timeout_s = r.positive(e->value, "pose_filter.localised_timeout_s");
  }
  if (const auto* e = Reader::find(entries, "relocalise_after")) {
    p.relocalise_after = r.integer(e->value, "pose_filter.relocalise_after", 0, 1000);
  }
}

void read_tracker(const Reader& r, const YAML::Node& node, estimate::TrackerParams& t) {
  const auto entries =
      r.mapping(node, "tracker",
                {"sigma_position_mm", "sigma_velocity_mm_s", "sigma_acceleration_mm_s2",
                 "initial_sigma_velocity_mm_s", "gate_mm", "max_speed_mm_s", "stale_s", "drop_s",
                 "sigma_k", "manoeuvre_chi2", "manoeuvre_sigma_velocity_mm_s"});
  const auto pos = [&](const char* key, double& out) {
    if (const auto* e = Reader::find(entries, key)) {
      out = r.positive(e->value, std::string("tracker.") + key);
    }
  };
  pos("sigma_position_mm", t.sigma_position_mm);
  pos("sigma_velocity_mm_s", t.sigma_velocity_mm_s);
  pos("sigma_acceleration_mm_s2", t.sigma_acceleration_mm_s2);
  pos("initial_sigma_velocity_mm_s", t.initial_sigma_velocity_mm_s);
  pos("gate_mm", t.gate_mm);
  pos("max_speed_mm_s", t.max_speed_mm_s);
  pos("stale_s", t.stale_s);
  pos("drop_s", t.drop_s);
  if (const auto* e = Reader::find(entries, "sigma_k")) {
    t.sigma_k = r.non_negative(e->value, "tracker.sigma_k");
  }
  if (const auto* e = Reader::find(entries, "manoeuvre_chi2")) {
    t.manoeuvre_chi2 = r.non_negative(e->value, "tracker.manoeuvre_chi2");
  }
  pos("manoeuvre_sigma_velocity_mm_s", t.manoeuvre_sigma_velocity_mm_s);
  if (t.drop_s <= t.stale_s) {
    const auto* e = Reader::find(entries, "drop_s");
    r.fail(e != nullptr ? e->value : node, "tracker.drop_s must be larger than stale_s");
  }
}

SensorsConfig read_config(const Reader& r, const YAML::Node& root) {
  const auto entries =
      r.mapping(root, "the sensors file", {"format", "udp", "can", "pose_filter", "tracker"});
  const auto* format = Reader::find(entries, "format");
  if (format == nullptr) r.fail(root, std::string("missing key 'format': expected ") + kFormat);
  if (!format->value.IsScalar() || format->value.Scalar() != kFormat) {
    r.fail(format->value, std::string("format must be ") + kFormat);
  }
  SensorsConfig c;
  if (const auto* u = Reader::find(entries, "udp")) read_udp(r, u->value, c.udp);
  if (const auto* k = Reader::find(entries, "can")) read_can(r, k->value, c);
  if (!c.udp.enabled && !c.can_pose.present && c.can_robot_count == 0) {
    r.fail(root, "the sensors file gives no source: expected 'udp' and/or 'can'");
  }
  if (const auto* f = Reader::find(entries, "pose_filter")) read_filter(r, f->value, c.pose_filter);
  if (const auto* t = Reader::find(entries, "tracker")) read_tracker(r, t->value, c.tracker);
  return c;
}

}  // namespace

SensorsConfig load_sensors_config_string(const std::string& yaml_text,
                                         const std::string& file_name) {
  const YAML::Node root = yamlio::parse(yaml_text, file_name);
  if (!root.IsDefined() || root.IsNull()) {
    throw Error(SourceLocation{file_name, 1, 1},
                std::string("empty sensors file: expected format: ") + kFormat);
  }
  return read_config(Reader(file_name), root);
}

SensorsConfig load_sensors_config_file(const std::string& path) {
  return load_sensors_config_string(yamlio::read_file(path), path);
}

}  // namespace nav::sensing
