// The UDP sensor messages (one JSON object per datagram): the non-allocating parser. An
// accepted message satisfies the schema's ranges and survives format + parse unchanged.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "nav/sensing/json_codec.hpp"

using namespace nav::sensing;

namespace {
bool same(const Message& a, const Message& b) {
  if (a.kind != b.kind) return false;
  if (a.kind == MessageKind::pose) {
    const PoseMessage &p = a.pose, &q = b.pose;
    return p.t_s == q.t_s && p.x_mm == q.x_mm && p.y_mm == q.y_mm && p.has_theta == q.has_theta &&
           (!p.has_theta ||
            (p.theta_rad == q.theta_rad && p.sigma_theta_rad == q.sigma_theta_rad)) &&
           p.sigma_xy_mm == q.sigma_xy_mm;
  }
  if (a.robots.t_s != b.robots.t_s || a.robots.count != b.robots.count) return false;
  for (std::size_t i = 0; i < a.robots.count; ++i) {
    const RobotReport &r = a.robots.robots[i], &s = b.robots.robots[i];
    if (r.id != s.id || r.x_mm != s.x_mm || r.y_mm != s.y_mm || r.radius_mm != s.radius_mm ||
        r.has_velocity != s.has_velocity)
      return false;
    if (r.has_velocity && (r.vx_mm_s != s.vx_mm_s || r.vy_mm_s != s.vy_mm_s)) return false;
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  Message m;
  const JsonParseResult r = parse_json_message(text, size, 1000.0, m);
  if (!r.ok()) {
    if (r.offset > size) std::abort();
    return 0;
  }
  if (m.kind == MessageKind::pose) {
    if (!(m.pose.sigma_xy_mm > 0.0) || !std::isfinite(m.pose.x_mm)) std::abort();
    if (m.pose.has_theta && !(m.pose.sigma_theta_rad > 0.0)) std::abort();
  } else if (m.kind == MessageKind::robots) {
    if (m.robots.count > kMaxRobots) std::abort();
    for (std::size_t i = 0; i < m.robots.count; ++i) {
      if (!(m.robots.robots[i].radius_mm > 0.0)) std::abort();
    }
  } else {
    std::abort();
  }
  if (!std::isfinite(m.pose.t_s) || !std::isfinite(m.robots.t_s)) std::abort();
  char out[2048];  // the UDP receive buffer size (kMaxDatagram)
  const std::size_t n = format_json_message(m, out, sizeof out);
  if (n == 0) std::abort();
  Message back;
  if (!parse_json_message(out, n, 0.0, back).ok() || !same(m, back)) std::abort();
  return 0;
}
