#include "nav/can/cia402_sim.hpp"

#include <algorithm>
#include <string>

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
    case 0x1016:
      if (sub == 0) return {1, true};
      return sub == 1 ? Entry{4, false} : Entry{-1, false};
    case 0x1017:
      return only_sub0(2, false);
    case 0x1018:
      if (sub == 0) return {1, true};
      return sub <= 4 ? Entry{4, true} : Entry{-1, true};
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

std::uint32_t SimulatedDrive::identity_value(std::uint8_t sub) const noexcept {
  switch (sub) {
    case 1:
      return kVendorId;
    case 2:
      return kProductCode;
    case 3:
      return kRevision;
    default:
      return 0x1000U + static_cast<std::uint32_t>(options_.node);  // serial number
  }
}

void SimulatedDrive::reset_communication() noexcept {
  heartbeat_ms_ = 0;
  consumer_ = 0;
  consumer_seen_ = false;
  consumer_tripped_ = false;
  transfer_ = SdoTransfer{};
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
      value = error_register_;
      break;
    case 0x1016:
      value = sub == 0 ? 1 : consumer_;
      break;
    case 0x1017:
      value = heartbeat_ms_;
      break;
    case 0x1018:
      value = sub == 0 ? 4 : identity_value(sub);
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
    case 0x1016:
      // Heartbeat consumer: node id in bits 16..23, time in ms in bits 0..15 (0: off).
      if ((v >> 24) != 0 || ((v >> 16) & 0xFF) > 127) return abort_code::value_range;
      consumer_ = v;
      consumer_seen_ = false;
      consumer_tripped_ = false;
      return 0;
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
      clear_errors();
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
    // The watchdog counts from here too: RPDOs received before (or none, when enabled over
    // SDO) must not make it fire at once.
    enabled_at_ = now_;
    if (watchdog_tripped_) clear_errors();  // the host is back
    watchdog_tripped_ = false;
  }
}

void SimulatedDrive::clear_errors() noexcept {
  if (error_register_ != 0 || error_code_ != 0) pending_error_reset_ = true;
  error_code_ = 0;
  error_register_ = 0;
}

void SimulatedDrive::lose_host(Bus& bus, std::uint16_t code) noexcept {
  error_code_ = code;
  // Error register (0x1001, sent in the EMCY too): communication error, and the generic bit
  // CiA 301 sets with any error.
  error_register_ |= kErrorRegisterCommunication | kErrorRegisterGeneric;
  pending_error_reset_ = false;
  send(emcy(options_.node, code, error_register_), bus);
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
  now_ = now;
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
        if (power_ == PowerState::operation_enabled) lose_host(bus, kEmcyRpdoTimeout);
        reset_communication();
        return true;
      default:
        return true;  // unknown command specifiers are ignored, like a real node
    }
    // Leaving operational loses the RPDOs: the same reaction as their timeout (0x6007).
    if (was_operational && nmt_ != NmtState::operational &&
        power_ == PowerState::operation_enabled) {
      lose_host(bus, kEmcyRpdoTimeout);
    }
    return true;
  }
  SdoRequest request;
  if (decode_sdo_request(f, options_.node, request)) {
    // No SDO in the stopped state (and none before boot-up).
    if (nmt_ == NmtState::stopped || nmt_ == NmtState::boot_up) return true;
    serve_sdo(request, bus);
    return true;
  }
  NmtState host_state{};
  if (consumer_node() != 0 && decode_heartbeat(f, consumer_node(), host_state)) {
    consumer_seen_ = true;
    consumer_last_ = now;
    consumer_tripped_ = false;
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

namespace {

constexpr const char* kDeviceName = "nav-sim CiA 402 drive";
constexpr const char* kHardwareVersion = "1.0";
constexpr const char* kSoftwareVersion = "nav-sim 1";

}  // namespace

bool SimulatedDrive::string_object(std::uint16_t index, std::uint8_t sub, const char*& text,
                                   std::size_t& length, bool& writable) const noexcept {
  if (sub != 0) return false;
  writable = false;
  switch (index) {
    case 0x1008:
      text = kDeviceName;
      break;
    case 0x1009:
      text = kHardwareVersion;
      break;
    case 0x100A:
      text = kSoftwareVersion;
      break;
    case 0x2000:
      text = reinterpret_cast<const char*>(label_.data());
      length = label_length_;
      writable = true;
      return true;
    default:
      return false;
  }
  length = std::char_traits<char>::length(text);
  return true;
}

void SimulatedDrive::serve_sdo(const SdoRequest& request, Bus& bus) noexcept {
  const int node = options_.node;
  SdoTransfer& t = transfer_;
  const auto abort = [&](std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
    t.active = false;
    send(sdo_abort(node, index, sub, code), bus);
  };
  const char* text = nullptr;
  std::size_t length = 0;
  bool writable = false;
  switch (request.kind) {
    case SdoRequestKind::download: {
      t.active = false;  // a new initiate ends any transfer in progress
      if (string_object(request.index, request.sub, text, length, writable)) {
        if (!writable) return abort(request.index, request.sub, abort_code::read_only);
        if (request.expedited) {
          // Up to 4 characters in one frame.
          const int n = request.size == 0 ? 4 : request.size;
          label_length_ = static_cast<std::size_t>(n);
          for (int i = 0; i < n; ++i) {
            label_[static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(request.value >> (8 * i));
          }
          send(sdo_download_reply(node, request.index, request.sub), bus);
          return;
        }
      } else if (request.expedited) {
        const std::uint32_t code =
            write_object(request.index, request.sub, request.value, request.size);
        if (code != 0) return abort(request.index, request.sub, code);
        send(sdo_download_reply(node, request.index, request.sub), bus);
        return;
      } else {
        // A segmented write of a numeric object: check it exists and is writable now.
        const Entry e = entry(request.index, request.sub);
        if (e.size == 0) return abort(request.index, request.sub, abort_code::no_object);
        if (e.size < 0) return abort(request.index, request.sub, abort_code::no_sub_index);
        if (e.read_only) return abort(request.index, request.sub, abort_code::read_only);
      }
      if (request.size_indicated && request.value > t.data.size()) {
        return abort(request.index, request.sub, abort_code::too_long);
      }
      t = SdoTransfer{};
      t.active = true;
      t.upload = false;
      t.index = request.index;
      t.sub = request.sub;
      t.expected = request.size_indicated ? request.value : 0;
      t.size_indicated = request.size_indicated;
      send(sdo_download_reply(node, request.index, request.sub), bus);
      return;
    }
    case SdoRequestKind::download_segment: {
      if (!t.active || t.upload) return abort(0, 0, abort_code::bad_command);
      if (request.toggle != t.toggle) return abort(t.index, t.sub, abort_code::toggle_bit);
      if (t.length + request.segment_length > t.data.size()) {
        return abort(t.index, t.sub, abort_code::too_long);
      }
      for (std::size_t i = 0; i < request.segment_length; ++i) {
        t.data[t.length++] = request.segment[i];
      }
      if (request.last) {
        t.active = false;
        if (t.size_indicated && t.length != t.expected) {
          return abort(t.index, t.sub, abort_code::length_mismatch);
        }
        if (string_object(t.index, t.sub, text, length, writable)) {
          label_ = t.data;
          label_length_ = t.length;
        } else {
          if (t.length == 0 || t.length > 4) {
            return abort(t.index, t.sub, abort_code::length_mismatch);
          }
          std::uint32_t v = 0;
          for (std::size_t i = 0; i < t.length; ++i) v |= std::uint32_t{t.data[i]} << (8 * i);
          const std::uint32_t code = write_object(t.index, t.sub, v, static_cast<int>(t.length));
          if (code != 0) return abort(t.index, t.sub, code);
        }
      }
      send(sdo_download_segment_reply(node, request.toggle), bus);
      t.toggle = !t.toggle;
      return;
    }
    case SdoRequestKind::upload: {
      t.active = false;
      if (string_object(request.index, request.sub, text, length, writable)) {
        if (length >= 1 && length <= 4) {
          std::uint32_t v = 0;
          for (std::size_t i = 0; i < length; ++i) {
            v |= std::uint32_t{static_cast<std::uint8_t>(text[i])} << (8 * i);
          }
          send(sdo_upload_reply(node, request.index, request.sub, v, static_cast<int>(length)),
               bus);
          return;
        }
        // Longer (or empty): segmented.
        t = SdoTransfer{};
        t.active = true;
        t.upload = true;
        t.index = request.index;
        t.sub = request.sub;
        for (std::size_t i = 0; i < length && i < t.data.size(); ++i) {
          t.data[i] = static_cast<std::uint8_t>(text[i]);
        }
        t.length = std::min(length, t.data.size());
        send(sdo_upload_segmented_reply(node, request.index, request.sub,
                                        static_cast<std::uint32_t>(t.length)),
             bus);
        return;
      }
      std::uint32_t value = 0;
      int size = 4;
      const std::uint32_t code = read_object(request.index, request.sub, value, size);
      if (code != 0) return abort(request.index, request.sub, code);
      send(sdo_upload_reply(node, request.index, request.sub, value, size), bus);
      return;
    }
    case SdoRequestKind::upload_segment: {
      if (!t.active || !t.upload) return abort(0, 0, abort_code::bad_command);
      if (request.toggle != t.toggle) return abort(t.index, t.sub, abort_code::toggle_bit);
      const std::size_t n = std::min<std::size_t>(7, t.length - t.pos);
      const bool last = t.pos + n == t.length;
      send(sdo_upload_segment(node, t.toggle, t.data.data() + t.pos, n, last), bus);
      t.pos += n;
      t.toggle = !t.toggle;
      if (last) t.active = false;
      return;
    }
    case SdoRequestKind::abort:
      t.active = false;  // the client gave up: no answer
      return;
    case SdoRequestKind::other:
      return abort(request.index, request.sub, abort_code::bad_command);
  }
}

void SimulatedDrive::raise_fault(std::uint16_t code, Bus& bus) noexcept {
  power_ = PowerState::fault;
  error_code_ = code;
  error_register_ |= kErrorRegisterGeneric;
  pending_error_reset_ = false;
  target_velocity_ = 0;
  send(emcy(options_.node, code, error_register_), bus);
}

void SimulatedDrive::update(MonoTime now, Bus& bus) noexcept {
  if (!booted_) {
    booted_ = true;
    nmt_ = NmtState::pre_operational;
    send(heartbeat(options_.node, NmtState::boot_up), bus);
    next_heartbeat_ = now;
    next_tpdo_ = {now, now};
  }
  now_ = now;
  if (pending_error_reset_) {
    pending_error_reset_ = false;
    send(emcy(options_.node, 0x0000, 0x00), bus);  // CiA 301: error reset / no error
  }
  if (options_.watchdog_s > 0.0 && power_ == PowerState::operation_enabled && !rpdo_timed_out_ &&
      now - std::max(last_rpdo_, enabled_at_) > from_seconds(options_.watchdog_s)) {
    rpdo_timed_out_ = true;  // once per silence (reaction none stays enabled)
    lose_host(bus, kEmcyRpdoTimeout);
  }
  // Heartbeat consumer (0x1016): armed by the first heartbeat of the host, then its silence
  // for the consumer time is a lost host, like lost RPDOs (EMCY 0x8130, the 0x6007 reaction).
  const auto consumer_ms = static_cast<std::uint16_t>(consumer_ & 0xFFFF);
  if (consumer_node() != 0 && consumer_ms > 0 && consumer_seen_ && !consumer_tripped_ &&
      now - consumer_last_ > std::chrono::milliseconds(consumer_ms)) {
    consumer_tripped_ = true;
    if (power_ == PowerState::operation_enabled) {
      lose_host(bus, kEmcyHeartbeatLost);
    } else {
      error_code_ = kEmcyHeartbeatLost;
      error_register_ |= kErrorRegisterCommunication | kErrorRegisterGeneric;
      send(emcy(options_.node, kEmcyHeartbeatLost, error_register_), bus);
    }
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
