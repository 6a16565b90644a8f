#include "nav/can/mapped.hpp"

#include <bit>
#include <cmath>

#include "nav/core/error.hpp"

namespace nav::can::mapped {
namespace {

std::uint64_t payload_le(const CanFrame& f) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < kMaxDlc; ++i) v |= std::uint64_t{f.data[i]} << (8 * i);
  return v;
}

void store_le(CanFrame& f, std::uint64_t v) {
  for (std::size_t i = 0; i < kMaxDlc; ++i) f.data[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t mask(int bits) { return bits >= 64 ? ~0ULL : (1ULL << bits) - 1; }

bool matches(const CanFrame& f, const SignalSpec& s) {
  return !f.rtr && f.id == s.id && f.extended == s.extended && f.dlc * 8 >= s.offset_bits + s.bits;
}

}  // namespace

bool extract(const CanFrame& f, const SignalSpec& s, double& value) {
  if (!matches(f, s)) return false;
  std::uint64_t raw = 0;
  if (s.big_endian) {
    const int first = s.offset_bits / 8;
    for (int i = 0; i < s.bits / 8; ++i)
      raw = (raw << 8) | f.data[static_cast<std::size_t>(first + i)];
  } else {
    raw = (payload_le(f) >> s.offset_bits) & mask(s.bits);
  }
  switch (s.type) {
    case SignalType::unsigned_int:
      value = static_cast<double>(raw);
      break;
    case SignalType::signed_int: {
      const std::uint64_t sign_bit = 1ULL << (s.bits - 1);
      value = (raw & sign_bit) != 0 ? static_cast<double>(static_cast<std::int64_t>(raw) -
                                                          static_cast<std::int64_t>(sign_bit << 1))
                                    : static_cast<double>(raw);
      break;
    }
    case SignalType::float32:
      value = static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
      break;
  }
  return true;
}

bool decode(const CanFrame& f, const SignalSpec& s, double& physical) {
  double raw = 0.0;
  if (!extract(f, s, raw) || !std::isfinite(raw)) return false;
  physical = raw * s.scale;
  return true;
}

void encode(CanFrame& f, const SignalSpec& s, double physical) {
  const double v = std::isfinite(physical) ? physical / s.scale : 0.0;
  std::uint64_t raw = 0;
  switch (s.type) {
    case SignalType::unsigned_int: {
      const double hi = static_cast<double>(mask(s.bits));
      raw = static_cast<std::uint64_t>(std::llround(std::fmin(std::fmax(v, 0.0), hi)));
      break;
    }
    case SignalType::signed_int: {
      const double hi = static_cast<double>(mask(s.bits - 1));
      const double lo = -hi - 1.0;
      const auto i = static_cast<std::int64_t>(std::llround(std::fmin(std::fmax(v, lo), hi)));
      raw = static_cast<std::uint64_t>(i) & mask(s.bits);
      break;
    }
    case SignalType::float32:
      raw = std::bit_cast<std::uint32_t>(static_cast<float>(v));
      break;
  }
  if (s.big_endian) {
    const int first = s.offset_bits / 8;
    const int n = s.bits / 8;
    for (int i = 0; i < n; ++i) {
      f.data[static_cast<std::size_t>(first + i)] =
          static_cast<std::uint8_t>(raw >> (8 * (n - 1 - i)));
    }
  } else {
    std::uint64_t p = payload_le(f);
    p &= ~(mask(s.bits) << s.offset_bits);
    p |= raw << s.offset_bits;
    store_le(f, p);
  }
}

MappedDrives::MappedDrives(Bus& bus, const DriveConfig& config)
    : BusWheelDrives(bus), config_(config) {
  if (config.protocol != DriveProtocolKind::mapped) {
    throw Error("MappedDrives needs a drive configuration with protocol: mapped");
  }
  for (std::size_t i = 0; i < 2; ++i) {
    const SignalSpec& s = config.mapped.wheels[i].setpoint;
    if (!s.present) throw Error("mapped drive configuration without a setpoint signal");
    sign_[i] = config.drives[i].sign < 0 ? -1.0 : 1.0;
    std::size_t k = 0;
    while (k < frame_count_ &&
           !(templates_[k].id == s.id && templates_[k].extended == s.extended)) {
      ++k;
    }
    if (k == frame_count_) {
      templates_[k] = CanFrame{};
      templates_[k].id = s.id;
      templates_[k].extended = s.extended;
      templates_[k].dlc = static_cast<std::uint8_t>(s.dlc);
      ++frame_count_;
    }
    frame_of_wheel_[i] = k;
  }
}

SendStatus MappedDrives::send_velocity(double left_mm_s, double right_mm_s) noexcept {
  const double mm_s[2] = {left_mm_s, right_mm_s};
  for (std::size_t k = 0; k < frame_count_; ++k) templates_[k].data = {};
  for (std::size_t i = 0; i < 2; ++i) {
    encode(templates_[frame_of_wheel_[i]], config_.mapped.wheels[i].setpoint, mm_s[i] * sign_[i]);
  }
  SendStatus r = SendStatus::ok;
  for (std::size_t k = 0; k < frame_count_; ++k) r = worse(r, send(templates_[k]));
  return r;
}

EnableStatus MappedDrives::enable(MonoTime) noexcept {
  bool ready = true;
  for (const WheelFeedback& w : feedback_.wheels) {
    if (w.fault) return EnableStatus::failed;
    ready = ready && w.has_odometry;
  }
  return ready ? EnableStatus::enabled : EnableStatus::in_progress;
}

SendStatus MappedDrives::idle() noexcept { return send_velocity(0.0, 0.0); }

bool MappedDrives::is_host_frame(const CanFrame& f) const noexcept {
  for (std::size_t k = 0; k < frame_count_; ++k) {
    if (f.id == templates_[k].id && f.extended == templates_[k].extended) return true;
  }
  return false;
}

void MappedDrives::handle_frame(const CanFrame& f) noexcept {
  for (std::size_t i = 0; i < 2; ++i) {
    const MappedWheelConfig& m = config_.mapped.wheels[i];
    WheelFeedback& w = feedback_.wheels[i];
    double v = 0.0;
    if (decode(f, m.velocity, v)) {
      w.velocity_mm_s = v * sign_[i];
      w.has_odometry = true;
      w.odometry_time = f.time;
      if (!m.heartbeat.present) {
        w.has_heartbeat = true;
        w.heartbeat_time = f.time;
      }
    }
    if (m.position.present && decode(f, m.position, v)) w.position_mm = v * sign_[i];
    if (m.heartbeat.present && f.id == m.heartbeat.id && f.extended == m.heartbeat.extended) {
      w.has_heartbeat = true;
      w.heartbeat_time = f.time;
    }
    double raw = 0.0;
    if (m.fault.present && extract(f, m.fault, raw)) {
      w.fault = raw != 0.0;
      w.fault_code = static_cast<std::uint32_t>(std::fabs(raw));
    }
    w.status = w.fault          ? AxisStatus::fault
               : w.has_odometry ? AxisStatus::enabled
                                : AxisStatus::unknown;
  }
}

}  // namespace nav::can::mapped
