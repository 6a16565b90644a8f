// Sensor CAN frames (pose and robot frames of a fixed sensors file): the decoder fed with
// arbitrary frames. Input: 14-byte records: can_id (4, little-endian; bit 31 extended, bit 30
// remote request), dlc (1, taken modulo 16 and capped at 8), data (8), dt (1, ms).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "nav/sensing/can_codec.hpp"
#include "nav/sensing/sensors_config.hpp"

using namespace nav::sensing;

namespace {
constexpr const char* kSensors = R"(format: tablenav-sensors/1
can:
  pose:
    id: 0x310
    x: {offset_bits: 0, bits: 16, type: signed, scale: 0.1}
    y: {offset_bits: 16, bits: 16, type: signed, scale: 0.1}
    theta: {offset_bits: 32, bits: 16, type: signed, scale: 0.0001}
    sigma_xy: {offset_bits: 48, bits: 8, type: signed, scale: 0.25}
    age: {offset_bits: 56, bits: 8, type: signed, scale: 0.001}
    sigma_theta_rad: 0.01
  robots:
    - id: 0x320
      x: {offset_bits: 0, bits: 16, type: signed}
      y: {offset_bits: 16, bits: 16, type: signed}
      vx: {offset_bits: 32, bits: 12, type: signed, scale: 2}
      vy: {offset_bits: 44, bits: 12, type: signed, scale: 2}
      valid: {offset_bits: 56, bits: 1, type: unsigned}
      radius_mm: 150
      latency_s: 0.03
    - id: 0x18FF0321
      dlc: 8
      x: {offset_bits: 0, bits: 16, type: signed}
      y: {offset_bits: 16, type: float32, endian: big}
      robot_id: {offset_bits: 48, bits: 8, type: signed}
      radius_mm: 150
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const SensorsConfig config = load_sensors_config_string(kSensors, "sensors.yaml");
  CanSensorCodec codec(config);
  double t = 10.0;
  for (std::size_t at = 0; at + 14 <= size; at += 14) {
    std::uint32_t word = 0;
    std::memcpy(&word, data + at, 4);
    nav::can::CanFrame f;
    f.extended = (word & 0x80000000u) != 0;
    f.rtr = (word & 0x40000000u) != 0;
    f.id = word & (f.extended ? nav::can::kExtendedIdMask : nav::can::kStandardIdMask);
    f.dlc = static_cast<std::uint8_t>(std::min<int>(data[at + 4] & 0x0F, 8));
    std::memcpy(f.data.data(), data + at + 5, 8);
    t += data[at + 13] * 1e-3;
    f.time = nav::can::MonoTime(nav::can::from_seconds(t));  // ns: t within 1e-9
    Message m;
    const CanDecodeStatus s = codec.decode(f, m);
    if (s != CanDecodeStatus::not_ours && !codec.is_sensor_frame(f)) std::abort();
    if (s != CanDecodeStatus::message) continue;
    if (m.kind == MessageKind::pose) {
      if (!(m.pose.sigma_xy_mm > 0.0) || !(m.pose.t_s <= t + 1e-6) || !std::isfinite(m.pose.x_mm)) {
        std::abort();
      }
    } else if (m.kind == MessageKind::robots) {
      if (m.robots.count != 1 || !(m.robots.robots[0].radius_mm > 0.0) ||
          !(m.robots.t_s <= t + 1e-6) || !std::isfinite(m.robots.robots[0].x_mm) ||
          m.robots.robots[0].id < -1) {
        std::abort();
      }
    } else {
      std::abort();
    }
  }
  const CanDecodeStats& st = codec.stats();
  if (st.malformed > 0 && st.first_error == CanDecodeError::none) std::abort();
  return 0;
}
