#include "nav/can/cia402_sim.hpp"

namespace nav::can::cia402 {
namespace {

bool valid(std::uint32_t cob_id) { return (cob_id & 0x80000000U) == 0; }

// Size in bytes of a dictionary entry, 0 when the object does not exist, -1 when the object
// exists but not the sub-index.
struct Entry {
  int size = 0;
  bool read_only = false;
};

Entry entry(std::uint16_t index, std::uint8_t sub) {
  const auto only_sub0 = [sub](int size, bool ro) {
    return sub == 0 ? Entry{size, ro} : Entry{-1, ro};
  };
  switch (index) {
    case 0x1000:
      return only_sub0(4, true);
    case 0x1001:
      return only_sub0(1, true);
    case 0x1017:
      return only_sub0(2, false);
    case 0x1400:
      if (sub == 0) return {1, true};
      if (sub == 1) return {4, false};
      if (sub == 2) return {1, false};
      return {-1, false};
    case 0x1800:
    case 0x1801:
      if (sub == 0) return {1, true};
      if (sub == 1) return {4, false};
      if (sub == 2) return {1, false};
      if (sub == 5) return {2, false};
      return {-1, false};
    case 0x1600:
    case 0x1A01:
      if (sub == 0) return {1, false};
      return sub <= 2 ? Entry{4, false} : Entry{-1, false};
    case 0x1A00:
      if (sub == 0) return {1, false};
      return sub == 1 ? Entry{4, false} : Entry{-1, false};
    case 0x6007:
      return only_sub0(2, false);
    case 0x603F:
      return only_sub0(2, true);
    case 0x6040:
      return only_sub0(2, false);
    case 0x6041:
      return only_sub0(2, true);
    case 0x6060:
      return only_sub0(1, false);
    case 0x6061:
      return only_sub0(1, true);
    case 0x6064:
    case 0x606C:
      return only_sub0(4, true);
    case 0x60FF:
      return only_sub0(4, false);
    default:
      return {0, false};
  }
}

// The one layout each PDO supports (cia402.hpp), and its predefined COB-ID.
struct Layout {
  const std::uint32_t* entries;
  std::uint8_t count;
  std::uint32_t base;
};
Layout rpdo_layout() { return {kRpdo1Mapping.data(), kRpdo1Mapping.size(), kRpdo1Base}; }
Layout tpdo_layout(std::size_t k) {
  return k == 0 ? Layout{kTpdo1Mapping.data(), kTpdo1Mapping.size(), kTpdo1Base}
                : Layout{kTpdo2Mapping.data(), kTpdo2Mapping.size(), kTpdo2Base};
}

}  // namespace

void SimulatedDrive::reset_communication() noexcept {
  heartbeat_ms_ = 0;
  rpdo_ = Pdo{};
  tpdo_ = {};
  booted_ = false;
  nmt_ = NmtState::boot_up;
}

std::uint32_t SimulatedDrive::read_object(std::uint16_t index, std::uint8_t sub,
                                          std::uint32_t& value, int& size) const noexcept {
  const Entry e = entry(index, sub);
  if (e.size == 0) return abort_code::no_object;
  if (e.size < 0) return abort_code::no_sub_index;
  size = e.size;
  const auto pdo_comm = [&](const Pdo& p) -> std::uint32_t {
    if (sub == 0) return index == 0x1400 ? 2 : 5;
    if (sub == 1) return p.cob_id;
    if (sub == 2) return p.transmission;
    return p.event_timer_ms;
  };
  const auto pdo_map = [&](const Pdo& p) -> std::uint32_t {
    return sub == 0 ? p.count : p.entries[sub - 1U];
  };
  switch (index) {
    case 0x1000:
      value = kDeviceType;
      break;
    case 0x1001:
      value = power_ == PowerState::fault ? 0x01 : 0x00;  // generic error
      break;
    case 0x1017:
      value = heartbeat_ms_;
      break;
    case 0x1400:
      value = pdo_comm(rpdo_);
      break;
    case 0x1800:
    case 0x1801:
      value = pdo_comm(tpdo_[index - 0x1800U]);
      break;
    case 0x1600:
      value = pdo_map(rpdo_);
      break;
    case 0x1A00:
    case 0x1A01:
      value = pdo_map(tpdo_[index - 0x1A00U]);
      break;
    case 0x6007:
      value = static_cast<std::uint16_t>(reaction_);
      break;
    case 0x603F:
      value = error_code_;
      break;
    case 0x6040:
      value = controlword_;
      break;
    case 0x6041:
      value = statusword();
      break;
    case 0x6060:
    case 0x6061:
      value = static_cast<std::uint8_t>(mode_);
      break;
    case 0x6064:
      value = static_cast<std::uint32_t>(position_);
      break;
    case 0x606C:
      value = static_cast<std::uint32_t>(velocity_);
      break;
    case 0x60FF:
      value = static_cast<std::uint32_t>(target_velocity_);
      break;
    default:
      return abort_code::no_object;
  }
  return 0;
}

std::uint32_t SimulatedDrive::write_object(std::uint16_t index, std::uint8_t sub, std::uint32_t v,
                                           int size) noexcept {
  const Entry e = entry(index, sub);
  if (e.size == 0) return abort_code::no_object;
  if (e.size < 0) return abort_code::no_sub_index;
  if (e.read_only) return abort_code::read_only;
  if (size != 0 && size != e.size) return abort_code::length_mismatch;
  // PDO communication: only the predefined COB-ID (the bit 31 "not valid" flag may change),
  // event-driven transmission.
  const auto pdo_comm = [&](Pdo& p, const Layout& layout) -> std::uint32_t {
    if (sub == 1) {
      if ((v & 0x7FF) != layout.base + static_cast<std::uint32_t>(options_.node))
        return abort_code::value_range;
      p.cob_id = v & 0x800007FFU;
    } else if (sub == 2) {
      if (v != 0xFE && v != 0xFF) return abort_code::value_range;
      p.transmission = static_cast<std::uint8_t>(v);
    } else {
      p.event_timer_ms = static_cast<std::uint16_t>(v);
    }
    return 0;
  };
  // PDO mapping (CiA 301): entries only while the PDO is not valid and its count is 0; the
  // count enables the mapping, which must be this drive's one layout.
  const auto pdo_map = [&](Pdo& p, const Layout& layout) -> std::uint32_t {
    if (valid(p.cob_id)) return abort_code::device_state;
    if (sub == 0) {
      if (v != 0) {
        if (v != layout.count) return abort_code::cannot_map;
        for (std::size_t i = 0; i < layout.count; ++i) {
          if (p.entries[i] != layout.entries[i]) return abort_code::cannot_map;
        }
      }
      p.count = static_cast<std::uint8_t>(v);
      return 0;
    }
    if (p.count != 0) return abort_code::device_state;
    p.entries[sub - 1U] = v;
    return 0;
  };
  switch (index) {
    case 0x1017:
      heartbeat_ms_ = static_cast<std::uint16_t>(v);
      return 0;
    case 0x1400:
      return pdo_comm(rpdo_, rpdo_layout());
    case 0x1800:
    case 0x1801:
      return pdo_comm(tpdo_[index - 0x1800U], tpdo_layout(index - 0x1800U));
    case 0x1600:
      return pdo_map(rpdo_, rpdo_layout());
    case 0x1A00:
    case 0x1A01:
      return pdo_map(tpdo_[index - 0x1A00U], tpdo_layout(index - 0x1A00U));
    case 0x6007: {
      const auto r = static_cast<std::int16_t>(v);
      if (r < 0 || r > 3) return abort_code::value_range;
      reaction_ = static_cast<WatchdogReaction>(r);
      return 0;
    }
    case 0x6040:
      apply_controlword(static_cast<std::uint16_t>(v));
      return 0;
    case 0x6060:
      // Profile velocity is the only mode simulated.
      if (static_cast<std::int8_t>(v) != kProfileVelocityMode) return abort_code::value_range;
      mode_ = kProfileVelocityMode;
      return 0;
    case 0x60FF:
      target_velocity_ = static_cast<std::int32_t>(v);
      return 0;
    default:
      return abort_code::no_object;
  }
}

void SimulatedDrive::apply_controlword(std::uint16_t cw) noexcept {
  // Device control commands by controlword bits (CiA 402 table): fault reset on a rising edge
  // of bit 7; else disable voltage (bit 1 clear), quick stop (bits 1,2 = 1,0), shutdown
  // (x110), switch on (0111), enable operation (1111), disable operation (0111 when enabled).
  const bool reset_edge = (cw & 0x80) != 0 && (controlword_ & 0x80) == 0;
  controlword_ = cw;
  if (power_ == PowerState::fault || power_ == PowerState::fault_reaction_active) {
    if (reset_edge) {
      power_ = PowerState::switch_on_disabled;
      error_code_ = 0;
    }
    return;
  }
  if ((cw & 0x80) != 0) return;  // fault reset outside fault: no state change
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x07) == 0x06;
  const bool switch_on = (cw & 0x0F) == 0x07;
  const bool enable = (cw & 0x0F) == 0x0F;
  const PowerState before = power_;
  switch (power_) {
    case PowerState::switch_on_disabled:
      if (shutdown) power_ = PowerState::ready_to_switch_on;
      break;
    case PowerState::ready_to_switch_on:
      if (disable_voltage || quick_stop) power_ = PowerState::switch_on_disabled;
      if (switch_on) power_ = PowerState::switched_on;
      if (enable) power_ = PowerState::operation_enabled;  // 3 then 4 at once, as drives allow
      break;
    case PowerState::switched_on:
      if (disable_voltage || quick_stop) power_ = PowerState::switch_on_disabled;
      if (shutdown) power_ = PowerState::ready_to_switch_on;
      if (enable) power_ = PowerState::operation_enabled;
      break;
    case PowerState::operation_enabled:
      if (disable_voltage) power_ = PowerState::switch_on_disabled;
      if (quick_stop) power_ = PowerState::quick_stop_active;
      if (shutdown) power_ = PowerState::ready_to_switch_on;
      if (switch_on) power_ = PowerState::switched_on;
      break;
    case PowerState::quick_stop_active:
      // Quick stop option 2 (the usual default): no way back to operation enabled but
      // through switch on disabled.
      if (disable_voltage) power_ = PowerState::switch_on_disabled;
      break;
    default:
      break;
  }
  if (power_ == PowerState::operation_enabled && before != PowerState::operation_enabled) {
    watchdog_tripped_ = false;
  }
}

void SimulatedDrive::lose_host(Bus& bus) noexcept {
  error_code_ = kEmcyRpdoTimeout;
  send(emcy(options_.node, kEmcyRpdoTimeout, 0x10), bus);  // error register: communication
  target_velocity_ = 0;
  switch (reaction_) {
    case WatchdogReaction::none:
      return;
    case WatchdogReaction::fault:
      power_ = PowerState::fault;
      break;
    case WatchdogReaction::disable_voltage:
      power_ = PowerState::switch_on_disabled;
      break;
    case WatchdogReaction::quick_stop:
      power_ = PowerState::quick_stop_active;
      break;
  }
  watchdog_tripped_ = true;
}

bool SimulatedDrive::handle(const CanFrame& f, MonoTime now, Bus& bus) noexcept {
  NmtCommand command{};
  int target = 0;
  if (decode_nmt(f, command, target)) {
    if (target != 0 && target != options_.node) return false;
    const bool was_operational = nmt_ == NmtState::operational;
    switch (command) {
      case NmtCommand::start:
        if (nmt_ != NmtState::boot_up) nmt_ = NmtState::operational;
        break;
      case NmtCommand::stop:
        nmt_ = NmtState::stopped;
        break;
      case NmtCommand::enter_pre_operational:
        nmt_ = NmtState::pre_operational;
        break;
      case NmtCommand::reset_node: {
        SimulatedDrive fresh(options_);
        fresh.silent = silent;
        *this = fresh;  // boot-up again at the next update
        return true;
      }
      case NmtCommand::reset_communication:
        if (power_ == PowerState::operation_enabled) lose_host(bus);
        reset_communication();
        return true;
      default:
        return true;  // unknown command specifiers are ignored, like a real node
    }
    // Leaving operational loses the RPDOs: the same reaction as their timeout (0x6007).
    if (was_operational && nmt_ != NmtState::operational &&
        power_ == PowerState::operation_enabled) {
      lose_host(bus);
    }
    return true;
  }
  SdoRequest request;
  if (decode_sdo_request(f, options_.node, request)) {
    // No SDO in the stopped state (and none before boot-up).
    if (nmt_ == NmtState::stopped || nmt_ == NmtState::boot_up) return true;
    std::uint32_t abort = 0;
    if (request.kind == SdoRequestKind::download) {
      abort = request.expedited
                  ? write_object(request.index, request.sub, request.value, request.size)
                  : abort_code::unsupported_access;  // no segmented transfers
      if (abort == 0) send(sdo_download_reply(options_.node, request.index, request.sub), bus);
    } else if (request.kind == SdoRequestKind::upload) {
      std::uint32_t value = 0;
      int size = 4;
      abort = read_object(request.index, request.sub, value, size);
      if (abort == 0)
        send(sdo_upload_reply(options_.node, request.index, request.sub, value, size), bus);
    } else {
      abort = abort_code::bad_command;
    }
    if (abort != 0) send(sdo_abort(options_.node, request.index, request.sub, abort), bus);
    return true;
  }
  std::uint16_t cw = 0;
  std::int32_t velocity = 0;
  if (decode_rpdo1(f, options_.node, cw, velocity)) {
    if (nmt_ != NmtState::operational || !valid(rpdo_.cob_id) || rpdo_.count == 0) return true;
    target_velocity_ = velocity;
    last_rpdo_ = now;
    rpdo_timed_out_ = false;
    apply_controlword(cw);
    return true;
  }
  return false;
}

void SimulatedDrive::raise_fault(std::uint16_t code, Bus& bus) noexcept {
  power_ = PowerState::fault;
  error_code_ = code;
  target_velocity_ = 0;
  send(emcy(options_.node, code, 0x01), bus);
}

void SimulatedDrive::update(MonoTime now, Bus& bus) noexcept {
  if (!booted_) {
    booted_ = true;
    nmt_ = NmtState::pre_operational;
    send(heartbeat(options_.node, NmtState::boot_up), bus);
    next_heartbeat_ = now;
    next_tpdo_ = {now, now};
  }
  if (options_.watchdog_s > 0.0 && power_ == PowerState::operation_enabled && !rpdo_timed_out_ &&
      now - last_rpdo_ > from_seconds(options_.watchdog_s)) {
    rpdo_timed_out_ = true;  // once per silence (reaction none stays enabled)
    lose_host(bus);
  }
  if (heartbeat_ms_ > 0 && now >= next_heartbeat_) {
    send(heartbeat(options_.node, nmt_), bus);
    next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
  }
  if (nmt_ != NmtState::operational) return;
  for (std::size_t k = 0; k < 2; ++k) {
    const Pdo& p = tpdo_[k];
    if (!valid(p.cob_id) || p.count == 0 || p.event_timer_ms == 0) continue;
    // Event-driven (type 0xFE/0xFF): on the timer, and the statusword also when it changes.
    const bool changed = k == 0 && statusword() != sent_statusword_;
    if (now < next_tpdo_[k] && !changed) continue;
    if (k == 0) {
      sent_statusword_ = statusword();
      send(tpdo1(options_.node, sent_statusword_), bus);
    } else {
      send(tpdo2(options_.node, position_, velocity_), bus);
    }
    next_tpdo_[k] = now + std::chrono::milliseconds(p.event_timer_ms);
  }
}

}  // namespace nav::can::cia402
