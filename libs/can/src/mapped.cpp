#include "nav/can/mapped.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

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
      raw = std::bit_cast<std::uint32_t>(v == 0.0 ? 0.0f : static_cast<float>(v));  // no −0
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

SimulatedDrives::SimulatedDrives(const DriveConfig& config, double watchdog_s)
    : config_(config), watchdog_s_(watchdog_s) {
  if (config.protocol != DriveProtocolKind::mapped) {
    throw Error("mapped::SimulatedDrives needs a drive configuration with protocol: mapped");
  }
  for (std::size_t i = 0; i < 2; ++i) {
    sign_[i] = config.drives[i].sign < 0 ? -1.0 : 1.0;
    const MappedWheelConfig& m = config.mapped.wheels[i];
    const std::array<std::pair<Kind, const SignalSpec*>, 4> signals{
        {{Kind::velocity, &m.velocity},
         {Kind::position, &m.position},
         {Kind::fault, &m.fault},
         {Kind::heartbeat, &m.heartbeat}}};
    for (const auto& [kind, s] : signals) {
      if (!s->present) continue;
      std::size_t k = 0;
      while (k < tx_count_ && !(tx_[k].frame.id == s->id && tx_[k].frame.extended == s->extended))
        ++k;
      TxFrame& t = tx_[k];
      if (k == tx_count_) {
        ++tx_count_;
        t.frame.id = s->id;
        t.frame.extended = s->extended;
        t.frame.dlc = 0;
      }
      t.signals[t.signal_count++] = Signal{i, kind};
      const int bytes = (s->offset_bits + s->bits + 7) / 8;
      t.frame.dlc = static_cast<std::uint8_t>(std::max({int{t.frame.dlc}, bytes, s->dlc}));
      if (s->period_s > 0.0 && (t.period_s == 0.0 || s->period_s < t.period_s))
        t.period_s = s->period_s;
    }
  }
  for (std::size_t k = 0; k < tx_count_; ++k) {
    TxFrame& t = tx_[k];
    if (t.period_s > 0.0) continue;
    // A frame without a period of its own (a position or fault signal alone) goes out with
    // its wheel's velocity.
    t.period_s = config.mapped.wheels[t.signals[0].wheel].velocity.period_s;
  }
}

const SignalSpec& SimulatedDrives::spec(const Signal& s) const {
  const MappedWheelConfig& m = config_.mapped.wheels[s.wheel];
  switch (s.kind) {
    case Kind::velocity:
      return m.velocity;
    case Kind::position:
      return m.position;
    case Kind::fault:
      return m.fault;
    case Kind::heartbeat:
      break;
  }
  return m.heartbeat;
}

unsigned SimulatedDrives::handle(const CanFrame& f, MonoTime now) noexcept {
  unsigned mask = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    double v = 0.0;
    if (!decode(f, config_.mapped.wheels[i].setpoint, v)) continue;
    WheelState& w = wheels_[i];
    w.setpoint_mm_s = v * sign_[i];
    w.commanded = true;
    w.tripped = false;
    w.last_setpoint = now;
    mask |= 1U << i;
  }
  return mask;
}

void SimulatedDrives::update(MonoTime now, Bus& bus) noexcept {
  if (!started_) {
    started_ = true;
    for (std::size_t k = 0; k < tx_count_; ++k) tx_[k].next = now;
  }
  for (WheelState& w : wheels_) {
    if (watchdog_s_ > 0.0 && w.commanded && now - w.last_setpoint > from_seconds(watchdog_s_)) {
      w.commanded = false;
      w.tripped = true;
    }
  }
  if (silent) return;
  for (std::size_t k = 0; k < tx_count_; ++k) {
    TxFrame& t = tx_[k];
    if (now < t.next) continue;
    t.frame.data = {};
    for (std::size_t j = 0; j < t.signal_count; ++j) {
      const Signal& s = t.signals[j];
      const WheelState& w = wheels_[s.wheel];
      switch (s.kind) {
        case Kind::velocity:
          encode(t.frame, spec(s), w.velocity_mm_s * sign_[s.wheel]);
          break;
        case Kind::position:
          encode(t.frame, spec(s), w.position_mm * sign_[s.wheel]);
          break;
        case Kind::fault:
          // The raw code: undo the scale encode() applies.
          encode(t.frame, spec(s), static_cast<double>(w.fault) * spec(s).scale);
          break;
        case Kind::heartbeat:
          break;  // any frame with the id
      }
    }
    t.frame.time = now;
    bus.try_send(t.frame);
    const Duration period = from_seconds(t.period_s);
    t.next += period;
    if (t.next < now) t.next = now + period;
  }
}

}  // namespace nav::can::mapped
