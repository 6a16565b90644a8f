#include "nav/can/cia402_sim.hpp"

namespace nav::can::cia402 {
namespace {

constexpr std::uint32_t kAbortNoObject = 0x06020000;
constexpr std::uint32_t kAbortValueRange = 0x06090030;
constexpr std::uint32_t kAbortUnsupported = 0x06010000;

CanFrame sdo_reply(int node, const CanFrame& request, std::uint32_t abort) {
  CanFrame r;
  r.id = kSdoResponseBase + static_cast<std::uint32_t>(node);
  r.dlc = 8;
  r.data[0] = abort == 0 ? 0x60 : 0x80;
  r.data[1] = request.data[1];
  r.data[2] = request.data[2];
  r.data[3] = request.data[3];
  for (std::size_t i = 0; i < 4; ++i) r.data[4 + i] = static_cast<std::uint8_t>(abort >> (8 * i));
  return r;
}

void put_le(CanFrame& f, std::size_t at, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i)
    f.data[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

bool SimulatedDrive::write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t v) noexcept {
  switch (index) {
    case 0x1017:
      heartbeat_ms_ = static_cast<std::uint16_t>(v);
      return true;
    case 0x6060:
      mode_ = static_cast<std::int8_t>(v);
      return mode_ == kProfileVelocityMode;
    case 0x1400:
      if (sub == 1) rpdo_cob_ = v;
      return sub == 1 || sub == 2;
    case 0x1800:
    case 0x1801: {
      const std::size_t k = index - 0x1800;
      if (sub == 1) tpdo_cob_[k] = v;
      if (sub == 5) tpdo_timer_ms_[k] = static_cast<std::uint16_t>(v);
      return sub == 1 || sub == 2 || sub == 5;
    }
    // The mappings are taken as written by Cia402Drives (the fixed layout in cia402.hpp).
    case 0x1600:
    case 0x1A00:
    case 0x1A01:
      return sub <= 2;
    default:
      return false;
  }
}

void SimulatedDrive::apply_controlword(std::uint16_t cw) noexcept {
  const PowerState s = decode_statusword(statusword_);
  if (s == PowerState::fault) {
    if ((cw & controlword::fault_reset) != 0) statusword_ = 0x0250;
    return;
  }
  if ((cw & 0x02) == 0) {
    statusword_ = 0x0250;  // disable voltage
  } else if ((cw & 0x07) == 0x06) {
    statusword_ = 0x0231;  // shutdown → ready to switch on (also from switched on / enabled)
  } else if ((cw & 0x0F) == 0x07 &&
             (s == PowerState::ready_to_switch_on || s == PowerState::operation_enabled)) {
    statusword_ = 0x0233;
  } else if ((cw & 0x0F) == 0x0F &&
             (s == PowerState::switched_on || s == PowerState::operation_enabled)) {
    statusword_ = 0x0237;
  }
}

bool SimulatedDrive::handle(const CanFrame& f, MonoTime now, Bus& bus) noexcept {
  if (f.extended || f.rtr) return false;
  const auto n = static_cast<std::uint32_t>(options_.node);
  if (f.id == 0 && f.dlc >= 2 && (f.data[1] == options_.node || f.data[1] == 0)) {
    switch (static_cast<NmtCommand>(f.data[0])) {
      case NmtCommand::start:
        nmt_ = NmtState::operational;
        break;
      case NmtCommand::stop:
        nmt_ = NmtState::stopped;
        break;
      case NmtCommand::enter_pre_operational:
        nmt_ = NmtState::pre_operational;
        break;
      case NmtCommand::reset_node:
      case NmtCommand::reset_communication:
        *this = SimulatedDrive(options_);
        break;
    }
    if (nmt_ != NmtState::operational) target_velocity_ = 0;
    return true;
  }
  if (f.id == kSdoRequestBase + n && f.dlc == 8) {
    if (nmt_ == NmtState::stopped) return true;
    std::uint32_t abort = 0;
    if ((f.data[0] & 0xE3) != 0x23) {
      abort = kAbortUnsupported;  // only expedited downloads with size
    } else {
      const int size = 4 - ((f.data[0] >> 2) & 3);
      std::uint32_t v = 0;
      for (int i = 0; i < size; ++i)
        v |= std::uint32_t{f.data[4 + static_cast<std::size_t>(i)]} << (8 * i);
      const auto index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
      if (!write_object(index, f.data[3], v))
        abort = index == 0x6060 ? kAbortValueRange : kAbortNoObject;
    }
    if (!silent) bus.try_send(sdo_reply(options_.node, f, abort));
    return true;
  }
  if (f.id == (rpdo_cob_ & 0x7FF) && (rpdo_cob_ & 0x80000000U) == 0 && f.dlc >= 6) {
    if (nmt_ != NmtState::operational) return true;
    const auto cw = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
    target_velocity_ = static_cast<std::int32_t>(
        std::uint32_t{f.data[2]} | (std::uint32_t{f.data[3]} << 8) |
        (std::uint32_t{f.data[4]} << 16) | (std::uint32_t{f.data[5]} << 24));
    last_rpdo_ = now;
    apply_controlword(cw);
    return true;
  }
  return false;
}

void SimulatedDrive::raise_fault(std::uint16_t code, Bus& bus) noexcept {
  statusword_ = 0x0218;
  target_velocity_ = 0;
  if (!silent) {
    bus.try_send(make_frame(kEmcyBase + static_cast<std::uint32_t>(options_.node),
                            {static_cast<std::uint8_t>(code), static_cast<std::uint8_t>(code >> 8),
                             0x01, 0, 0, 0, 0, 0}));
  }
}

void SimulatedDrive::update(MonoTime now, Bus& bus) noexcept {
  if (!booted_) {
    booted_ = true;
    nmt_ = NmtState::pre_operational;
    if (!silent) bus.try_send(heartbeat(options_.node, NmtState::boot_up));
    next_heartbeat_ = now;
    next_tpdo_ = {now, now};
  }
  if (options_.watchdog_s > 0.0 && power_state() == PowerState::operation_enabled &&
      now - last_rpdo_ > from_seconds(options_.watchdog_s)) {
    raise_fault(kEmcyRpdoTimeout, bus);
  }
  if (silent) return;
  if (heartbeat_ms_ > 0 && now >= next_heartbeat_) {
    bus.try_send(heartbeat(options_.node, nmt_));
    next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
  }
  if (nmt_ != NmtState::operational) return;
  for (std::size_t k = 0; k < 2; ++k) {
    if ((tpdo_cob_[k] & 0x80000000U) != 0 || tpdo_timer_ms_[k] == 0 || now < next_tpdo_[k])
      continue;
    CanFrame f;
    f.id = tpdo_cob_[k] & 0x7FF;
    if (k == 0) {
      f.dlc = 2;
      put_le(f, 0, statusword_, 2);
    } else {
      f.dlc = 8;
      put_le(f, 0, static_cast<std::uint32_t>(position_), 4);
      put_le(f, 4, static_cast<std::uint32_t>(velocity_), 4);
    }
    bus.try_send(f);
    next_tpdo_[k] = now + std::chrono::milliseconds(tpdo_timer_ms_[k]);
  }
}

}  // namespace nav::can::cia402
