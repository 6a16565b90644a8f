#include "nav/can/cia402.hpp"

#include <cmath>
#include <limits>

#include "nav/core/error.hpp"

namespace nav::can::cia402 {
namespace {

void put_le(CanFrame& f, std::size_t at, std::uint32_t v, int size) {
  for (int i = 0; i < size; ++i) {
    f.data[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }
}
std::uint32_t get_le(const CanFrame& f, std::size_t at, int size) {
  std::uint32_t v = 0;
  for (int i = 0; i < size; ++i) {
    v |= std::uint32_t{f.data[at + static_cast<std::size_t>(i)]} << (8 * i);
  }
  return v;
}

std::uint16_t period_ms(double s) {
  return static_cast<std::uint16_t>(std::lround(std::min(std::max(s, 0.001), 65.535) * 1000.0));
}

std::int32_t saturate_i32(double v) {
  if (!std::isfinite(v)) return 0;
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::lround(std::min(std::max(v, lo), hi)));
}

}  // namespace

const char* to_string(PowerState s) {
  switch (s) {
    case PowerState::unknown:
      return "unknown";
    case PowerState::not_ready_to_switch_on:
      return "not ready to switch on";
    case PowerState::switch_on_disabled:
      return "switch on disabled";
    case PowerState::ready_to_switch_on:
      return "ready to switch on";
    case PowerState::switched_on:
      return "switched on";
    case PowerState::operation_enabled:
      return "operation enabled";
    case PowerState::quick_stop_active:
      return "quick stop active";
    case PowerState::fault_reaction_active:
      return "fault reaction active";
    case PowerState::fault:
      return "fault";
  }
  return "?";
}

PowerState decode_statusword(std::uint16_t sw) {
  // CiA 402 table: bits 0-3 (ready, switched on, op enabled, fault), 5 (quick stop),
  // 6 (switch on disabled).
  if ((sw & 0x4F) == 0x00) return PowerState::not_ready_to_switch_on;
  if ((sw & 0x4F) == 0x40) return PowerState::switch_on_disabled;
  if ((sw & 0x6F) == 0x21) return PowerState::ready_to_switch_on;
  if ((sw & 0x6F) == 0x23) return PowerState::switched_on;
  if ((sw & 0x6F) == 0x27) return PowerState::operation_enabled;
  if ((sw & 0x6F) == 0x07) return PowerState::quick_stop_active;
  if ((sw & 0x4F) == 0x0F) return PowerState::fault_reaction_active;
  if ((sw & 0x4F) == 0x08) return PowerState::fault;
  return PowerState::unknown;
}

std::uint16_t next_controlword(PowerState state) {
  switch (state) {
    case PowerState::switch_on_disabled:
      return controlword::shutdown;
    case PowerState::ready_to_switch_on:
      return controlword::switch_on;
    case PowerState::switched_on:
    case PowerState::operation_enabled:
      return controlword::enable_operation;
    case PowerState::quick_stop_active:
      return controlword::disable_voltage;
    case PowerState::fault:
      return controlword::fault_reset;
    case PowerState::unknown:
    case PowerState::not_ready_to_switch_on:
    case PowerState::fault_reaction_active:
      return controlword::disable_voltage;
  }
  return controlword::disable_voltage;
}

std::uint16_t statusword_of(PowerState state) {
  switch (state) {
    case PowerState::unknown:
    case PowerState::not_ready_to_switch_on:
      return 0x0000;
    case PowerState::switch_on_disabled:
      return 0x0250;
    case PowerState::ready_to_switch_on:
      return 0x0231;
    case PowerState::switched_on:
      return 0x0233;
    case PowerState::operation_enabled:
      return 0x0237;
    case PowerState::quick_stop_active:
      return 0x0217;
    case PowerState::fault_reaction_active:
      return 0x021F;
    case PowerState::fault:
      return 0x0218;
  }
  return 0x0000;
}

CanFrame nmt(NmtCommand command, int node) {
  return make_frame(0x000, {static_cast<std::uint8_t>(command), static_cast<std::uint8_t>(node)});
}

namespace {

// An SDO frame: command byte, index (LE), sub, four data bytes.
CanFrame sdo_frame(std::uint32_t id, std::uint8_t command, std::uint16_t index, std::uint8_t sub,
                   std::uint32_t data, int size) {
  CanFrame f;
  f.id = id;
  f.dlc = 8;
  f.data[0] = command;
  put_le(f, 1, index, 2);
  f.data[3] = sub;
  put_le(f, 4, data, size);
  return f;
}

std::uint32_t sdo_request_id(int node) {
  return kSdoRequestBase + static_cast<std::uint32_t>(node);
}
std::uint32_t sdo_reply_id(int node) { return kSdoResponseBase + static_cast<std::uint32_t>(node); }

bool is_data(const CanFrame& f, std::uint32_t id, std::size_t min_dlc) {
  return !f.extended && !f.rtr && f.id == id && f.dlc >= min_dlc;
}

}  // namespace

CanFrame sdo_download(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                      int size) {
  // ccs=1 (download), expedited, size indicated; n = 4 - size unused bytes.
  return sdo_frame(sdo_request_id(node), static_cast<std::uint8_t>(0x23 | ((4 - size) << 2)), index,
                   sub, value, size);
}

CanFrame sdo_upload(int node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(sdo_request_id(node), 0x40, index, sub, 0, 4);  // ccs=2
}

CanFrame rpdo1(int node, std::uint16_t cw, std::int32_t target_velocity) {
  CanFrame f;
  f.id = kRpdo1Base + static_cast<std::uint32_t>(node);
  f.dlc = 6;
  put_le(f, 0, cw, 2);
  put_le(f, 2, static_cast<std::uint32_t>(target_velocity), 4);
  return f;
}

CanFrame heartbeat(int node, NmtState state) {
  return make_frame(kHeartbeatBase + static_cast<std::uint32_t>(node),
                    {static_cast<std::uint8_t>(state)});
}

CanFrame sdo_download_reply(int node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(sdo_reply_id(node), 0x60, index, sub, 0, 4);  // scs=3
}

CanFrame sdo_upload_reply(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                          int size) {
  // scs=2, expedited, size indicated.
  return sdo_frame(sdo_reply_id(node), static_cast<std::uint8_t>(0x43 | ((4 - size) << 2)), index,
                   sub, value, size);
}

CanFrame sdo_abort(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  return sdo_frame(sdo_reply_id(node), 0x80, index, sub, code, 4);
}

namespace {

CanFrame sdo_segment_frame(std::uint32_t id, std::uint8_t command, bool toggle,
                           const std::uint8_t* data, std::size_t n, bool last) {
  CanFrame f;
  f.id = id;
  f.dlc = 8;
  if (n > 7) n = 7;
  f.data[0] =
      static_cast<std::uint8_t>(command | (toggle ? 0x10 : 0) | ((7 - n) << 1) | (last ? 0x01 : 0));
  for (std::size_t i = 0; i < n; ++i) f.data[1 + i] = data[i];
  return f;
}

}  // namespace

CanFrame sdo_download_segmented(int node, std::uint16_t index, std::uint8_t sub,
                                std::uint32_t size) {
  return sdo_frame(sdo_request_id(node), 0x21, index, sub, size, 4);  // ccs=1, s=1, e=0
}

CanFrame sdo_download_segment(int node, bool toggle, const std::uint8_t* data, std::size_t n,
                              bool last) {
  return sdo_segment_frame(sdo_request_id(node), 0x00, toggle, data, n, last);  // ccs=0
}

CanFrame sdo_upload_segment_request(int node, bool toggle) {
  CanFrame f;
  f.id = sdo_request_id(node);
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>(0x60 | (toggle ? 0x10 : 0));  // ccs=3
  return f;
}

CanFrame sdo_upload_segmented_reply(int node, std::uint16_t index, std::uint8_t sub,
                                    std::uint32_t size) {
  return sdo_frame(sdo_reply_id(node), 0x41, index, sub, size, 4);  // scs=2, s=1, e=0
}

CanFrame sdo_upload_segment(int node, bool toggle, const std::uint8_t* data, std::size_t n,
                            bool last) {
  return sdo_segment_frame(sdo_reply_id(node), 0x00, toggle, data, n, last);  // scs=0
}

CanFrame sdo_download_segment_reply(int node, bool toggle) {
  CanFrame f;
  f.id = sdo_reply_id(node);
  f.dlc = 8;
  f.data[0] = static_cast<std::uint8_t>(0x20 | (toggle ? 0x10 : 0));  // scs=1
  return f;
}

CanFrame sdo_client_abort(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  return sdo_frame(sdo_request_id(node), 0x80, index, sub, code, 4);
}

CanFrame tpdo1(int node, std::uint16_t statusword) {
  CanFrame f;
  f.id = kTpdo1Base + static_cast<std::uint32_t>(node);
  f.dlc = 2;
  put_le(f, 0, statusword, 2);
  return f;
}

CanFrame tpdo2(int node, std::int32_t position, std::int32_t velocity) {
  CanFrame f;
  f.id = kTpdo2Base + static_cast<std::uint32_t>(node);
  f.dlc = 8;
  put_le(f, 0, static_cast<std::uint32_t>(position), 4);
  put_le(f, 4, static_cast<std::uint32_t>(velocity), 4);
  return f;
}

CanFrame emcy(int node, std::uint16_t error_code, std::uint8_t error_register) {
  CanFrame f;
  f.id = kEmcyBase + static_cast<std::uint32_t>(node);
  f.dlc = 8;
  put_le(f, 0, error_code, 2);
  f.data[2] = error_register;
  return f;
}

bool decode_sdo_reply(const CanFrame& f, int node, SdoReply& out) {
  if (!is_data(f, sdo_reply_id(node), 4)) return false;
  out.index = static_cast<std::uint16_t>(get_le(f, 1, 2));
  out.sub = f.data[3];
  out.abort_code = 0;
  out.value = 0;
  out.size = 0;
  out.segment_length = 0;
  out.toggle = (f.data[0] & 0x10) != 0;
  out.last = false;
  const std::uint8_t scs = f.data[0] & 0xE0;
  if (f.data[0] == 0x60) {
    out.kind = SdoReplyKind::download_ok;
  } else if (scs == 0x80 && f.dlc >= 8) {
    out.kind = SdoReplyKind::abort;
    out.abort_code = get_le(f, 4, 4);
  } else if (scs == 0x40 && (f.data[0] & 0x02) != 0 && f.dlc >= 8) {
    out.kind = SdoReplyKind::upload_ok;
    out.size = (f.data[0] & 0x01) != 0 ? 4 - ((f.data[0] >> 2) & 3) : 0;
    out.value = get_le(f, 4, out.size == 0 ? 4 : out.size);
  } else if (scs == 0x40 && f.dlc >= 8) {
    out.kind = SdoReplyKind::upload_segmented;
    out.value = (f.data[0] & 0x01) != 0 ? get_le(f, 4, 4) : 0;
  } else if (scs == 0x00 && f.dlc >= 8) {
    // Segments carry no index: the caller knows which transfer is running.
    out.index = 0;
    out.sub = 0;
    out.kind = SdoReplyKind::upload_segment;
    out.segment_length = 7 - ((f.data[0] >> 1) & 7);
    out.last = (f.data[0] & 0x01) != 0;
    for (std::size_t i = 0; i < out.segment_length; ++i) out.segment[i] = f.data[1 + i];
  } else if (scs == 0x20 && (f.data[0] & 0x0F) == 0) {
    out.index = 0;
    out.sub = 0;
    out.kind = SdoReplyKind::download_segment_ok;
  } else {
    out.kind = SdoReplyKind::other;
  }
  return true;
}

bool decode_nmt(const CanFrame& f, NmtCommand& command, int& target) {
  if (!is_data(f, 0x000, 2)) return false;
  command = static_cast<NmtCommand>(f.data[0]);
  target = f.data[1];
  return true;
}

bool decode_sdo_request(const CanFrame& f, int node, SdoRequest& out) {
  if (!is_data(f, sdo_request_id(node), 8)) return false;
  out = SdoRequest{};
  out.index = static_cast<std::uint16_t>(get_le(f, 1, 2));
  out.sub = f.data[3];
  out.toggle = (f.data[0] & 0x10) != 0;
  switch (f.data[0] & 0xE0) {
    case 0x20:  // ccs=1: initiate download
      out.kind = SdoRequestKind::download;
      out.expedited = (f.data[0] & 0x02) != 0;
      out.size_indicated = (f.data[0] & 0x01) != 0;
      if (out.expedited) {
        out.size = out.size_indicated ? 4 - ((f.data[0] >> 2) & 3) : 0;
        out.value = get_le(f, 4, out.size == 0 ? 4 : out.size);
      } else {
        out.value = out.size_indicated ? get_le(f, 4, 4) : 0;  // the segmented size
      }
      break;
    case 0x40:  // ccs=2: initiate upload
      out.kind = SdoRequestKind::upload;
      break;
    case 0x00:  // ccs=0: download segment
      out.kind = SdoRequestKind::download_segment;
      out.index = 0;
      out.sub = 0;
      out.segment_length = 7 - ((f.data[0] >> 1) & 7);
      out.last = (f.data[0] & 0x01) != 0;
      for (std::size_t i = 0; i < out.segment_length; ++i) out.segment[i] = f.data[1 + i];
      break;
    case 0x60:  // ccs=3: upload segment
      out.kind = SdoRequestKind::upload_segment;
      out.index = 0;
      out.sub = 0;
      break;
    case 0x80:  // ccs=4: abort
      out.kind = SdoRequestKind::abort;
      out.value = get_le(f, 4, 4);
      break;
    default:
      out.kind = SdoRequestKind::other;
  }
  return true;
}

bool decode_rpdo1(const CanFrame& f, int node, std::uint16_t& cw, std::int32_t& target_velocity) {
  if (!is_data(f, kRpdo1Base + static_cast<std::uint32_t>(node), 6)) return false;
  cw = static_cast<std::uint16_t>(get_le(f, 0, 2));
  target_velocity = static_cast<std::int32_t>(get_le(f, 2, 4));
  return true;
}

bool decode_heartbeat(const CanFrame& f, int node, NmtState& state) {
  if (!is_data(f, kHeartbeatBase + static_cast<std::uint32_t>(node), 1)) return false;
  state = static_cast<NmtState>(f.data[0] & 0x7F);  // bit 7: node guarding toggle
  return true;
}

bool decode_tpdo1(const CanFrame& f, int node, std::uint16_t& statusword) {
  if (!is_data(f, kTpdo1Base + static_cast<std::uint32_t>(node), 2)) return false;
  statusword = static_cast<std::uint16_t>(get_le(f, 0, 2));
  return true;
}

bool decode_tpdo2(const CanFrame& f, int node, std::int32_t& position, std::int32_t& velocity) {
  if (!is_data(f, kTpdo2Base + static_cast<std::uint32_t>(node), 8)) return false;
  position = static_cast<std::int32_t>(get_le(f, 0, 4));
  velocity = static_cast<std::int32_t>(get_le(f, 4, 4));
  return true;
}

bool decode_emcy(const CanFrame& f, int node, std::uint16_t& error_code) {
  if (!is_data(f, kEmcyBase + static_cast<std::uint32_t>(node), 2)) return false;
  error_code = static_cast<std::uint16_t>(get_le(f, 0, 2));
  return true;
}

std::array<SdoWrite, kSetupWrites> setup_writes(int node, const Cia402Config& c) {
  const auto n = static_cast<std::uint32_t>(node);
  const std::uint32_t invalid = 0x80000000U;  // COB-ID bit 31: PDO disabled while remapped
  const std::uint16_t hb = period_ms(c.heartbeat_period_s);
  const std::uint16_t pdo = period_ms(c.pdo_period_s);
  return {{
      {0x1017, 0x00, hb, 2},
      {0x6060, 0x00, static_cast<std::uint32_t>(kProfileVelocityMode), 1},
      {0x1400, 0x01, invalid | (kRpdo1Base + n), 4},
      {0x1600, 0x00, 0, 1},
      {0x1600, 0x01, kRpdo1Mapping[0], 4},
      {0x1600, 0x02, kRpdo1Mapping[1], 4},
      {0x1600, 0x00, 2, 1},
      {0x1400, 0x02, 0xFF, 1},
      {0x1400, 0x01, kRpdo1Base + n, 4},
      {0x1800, 0x01, invalid | (kTpdo1Base + n), 4},
      {0x1A00, 0x00, 0, 1},
      {0x1A00, 0x01, kTpdo1Mapping[0], 4},
      {0x1A00, 0x00, 1, 1},
      {0x1800, 0x02, 0xFF, 1},
      {0x1800, 0x05, pdo, 2},
      {0x1800, 0x01, kTpdo1Base + n, 4},
      {0x1801, 0x01, invalid | (kTpdo2Base + n), 4},
      {0x1A01, 0x00, 0, 1},
      {0x1A01, 0x01, kTpdo2Mapping[0], 4},
      {0x1A01, 0x02, kTpdo2Mapping[1], 4},
      {0x1A01, 0x00, 2, 1},
      {0x1801, 0x02, 0xFF, 1},
      {0x1801, 0x05, pdo, 2},
      {0x1801, 0x01, kTpdo2Base + n, 4},
  }};
}

std::size_t setup_steps(int node, const Cia402Config& c, std::array<SdoStep, kMaxSetupSteps>& out) {
  std::size_t n = 0;
  const auto read = [&](std::uint16_t index, std::uint8_t sub, bool optional) {
    out[n++] = SdoStep{true, index, sub, 0, 4, optional};
  };
  // Identity first: a drive that is not what the configuration says is not enabled.
  read(0x1000, 0, false);
  read(0x1018, 1, false);
  read(0x1018, 2, true);
  read(0x1018, 3, true);
  read(0x1018, 4, true);
  read(0x1008, 0, true);  // device name: a string, usually a segmented upload
  if (c.heartbeat_consumer_s > 0) {
    // The drive watches the host's heartbeat: bits 16..23 node, 0..15 time in ms.
    const std::uint32_t v =
        (static_cast<std::uint32_t>(c.host_node) << 16) | period_ms(c.heartbeat_consumer_s);
    out[n++] = SdoStep{false, 0x1016, 1, v, 4, false};
  }
  out[n++] = SdoStep{false, 0x6007, 0, static_cast<std::uint32_t>(c.on_host_loss), 2, false};
  for (const SdoWrite& w : setup_writes(node, c)) {
    out[n++] = SdoStep{false, w.index, w.sub, w.value, w.size, false};
  }
  return n;
}

Cia402Drives::Cia402Drives(Bus& bus, const DriveConfig& config)
    : BusWheelDrives(bus), config_(config) {
  host_heartbeat_ = config.cia402.heartbeat_consumer_s > 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const int id = config.drives[i].node;
    if (id < 1 || id > 127) {
      throw Error("CiA 402 node id " + std::to_string(id) + " out of range 1..127");
    }
    if (host_heartbeat_ && id == config.cia402.host_node) {
      throw Error("CiA 402 node id " + std::to_string(id) +
                  " is the host's heartbeat node (cia402.host_node)");
    }
    nodes_[i].id = id;
    nodes_[i].step_count = setup_steps(id, config.cia402, nodes_[i].steps);
    nodes_[i].scale = make_wheel_scale(config.wheel, config.drives[i].sign);
  }
  if (nodes_[0].id == nodes_[1].id) {
    throw Error("CiA 402 left and right wheels share node id " + std::to_string(nodes_[0].id));
  }
}

SendStatus Cia402Drives::send_velocity(double left_mm_s, double right_mm_s) noexcept {
  const double mm_s[2] = {left_mm_s, right_mm_s};
  SendStatus r = SendStatus::ok;
  for (std::size_t i = 0; i < 2; ++i) {
    const Node& n = nodes_[i];
    const double units = n.scale.to_motor_rev_s(mm_s[i]) * config_.cia402.velocity_units_per_rev_s;
    // Until operation is enabled the velocity is forced to zero whatever the caller asks.
    const bool live = n.phase == Phase::enabled;
    r = worse(r, send(rpdo1(n.id, n.controlword, live ? saturate_i32(units) : 0)));
  }
  // The host's heartbeat for the drives' consumers (0x1016), once a cycle: faster than the
  // consumer time by design, and on the cycle's schedule so a replay sends it again as
  // recorded.
  if (host_heartbeat_)
    r = worse(r, send(heartbeat(config_.cia402.host_node, NmtState::operational)));
  return r;
}

void Cia402Drives::send_write(Node& n, MonoTime now) noexcept {
  const SdoStep& w = n.steps[n.next_write];
  send(w.read ? sdo_upload(n.id, w.index, w.sub)
              : sdo_download(n.id, w.index, w.sub, w.value, w.size));
  n.segmented = false;
  n.toggle = false;
  n.received = 0;
  n.awaiting = true;
  n.sent_time = now;
  ++n.attempts;
}

EnableStatus Cia402Drives::step(Node& n, WheelFeedback& w, MonoTime now) noexcept {
  switch (n.phase) {
    case Phase::pre_operational:
      send(nmt(NmtCommand::enter_pre_operational, n.id));
      n.phase = Phase::configuring;
      n.next_write = 0;
      n.attempts = 0;
      n.identity = DriveIdentity{};
      send_write(n, now);
      w.status = AxisStatus::enabling;
      return EnableStatus::in_progress;
    case Phase::configuring:
      if (n.abort_code != 0) {
        n.phase = Phase::failed;
        return EnableStatus::failed;
      }
      if (n.next_write < n.step_count) {
        // Replies advance the sequence as they arrive (handle_frame); here only timeouts.
        if (now - n.sent_time >= from_seconds(config_.cia402.sdo_timeout_s)) {
          if (n.attempts > config_.cia402.sdo_retries) {
            n.abort_code = abort_code::sdo_timeout;
            n.phase = Phase::failed;
            return EnableStatus::failed;
          }
          send_write(n, now);
        }
        return EnableStatus::in_progress;
      }
      n.phase = Phase::starting;
      [[fallthrough]];
    case Phase::starting:
      send(nmt(NmtCommand::start, n.id));
      n.phase = Phase::power;
      n.controlword = controlword::shutdown;
      return EnableStatus::in_progress;
    case Phase::power:
      if (n.power == PowerState::fault || n.power == PowerState::fault_reaction_active) {
        n.phase = Phase::failed;
        return EnableStatus::failed;
      }
      if (n.power == PowerState::operation_enabled) {
        n.phase = Phase::enabled;
        n.controlword = controlword::enable_operation;
        return EnableStatus::enabled;
      }
      // Sent with the next setpoint (RPDO1 carries both).
      n.controlword = next_controlword(n.power);
      return EnableStatus::in_progress;
    case Phase::enabled:
      return n.power == PowerState::operation_enabled ? EnableStatus::enabled
                                                      : EnableStatus::in_progress;
    case Phase::failed:
      return EnableStatus::failed;
  }
  return EnableStatus::failed;
}

EnableStatus Cia402Drives::enable(MonoTime now) noexcept {
  EnableStatus all = EnableStatus::enabled;
  for (std::size_t i = 0; i < 2; ++i) {
    const EnableStatus s = step(nodes_[i], feedback_.wheels[i], now);
    if (s == EnableStatus::failed) all = EnableStatus::failed;
    if (s == EnableStatus::in_progress && all != EnableStatus::failed) {
      all = EnableStatus::in_progress;
    }
  }
  return all;
}

void Cia402Drives::handle_sdo_reply(Node& n, const SdoReply& reply, MonoTime time) noexcept {
  if (!n.awaiting || n.phase != Phase::configuring || n.next_write >= n.step_count) return;
  const SdoStep& want = n.steps[n.next_write];
  if (n.segmented) {
    // Segments carry no index: they belong to the upload in progress.
    if (reply.kind == SdoReplyKind::abort) {
      n.awaiting = false;
      if (want.optional) return finish_step(n, reply, time);
      n.abort_code = reply.abort_code == 0 ? 0xFFFFFFFFU : reply.abort_code;
      return;
    }
    if (reply.kind != SdoReplyKind::upload_segment || reply.toggle != n.toggle) return;
    if (want.index == 0x1008) {
      for (std::size_t i = 0; i < reply.segment_length && n.received < 32; ++i) {
        n.identity.name[n.received++] = static_cast<char>(reply.segment[i]);
      }
      n.identity.name[n.received] = '\0';
    }
    if (reply.last) {
      n.awaiting = false;
      return finish_step(n, reply, time);
    }
    n.toggle = !n.toggle;
    send(sdo_upload_segment_request(n.id, n.toggle));
    n.sent_time = time;
    return;
  }
  if (reply.index != want.index || reply.sub != want.sub) return;
  if (reply.kind == SdoReplyKind::abort) {
    n.awaiting = false;
    if (want.read && want.optional) return finish_step(n, reply, time);
    n.abort_code = reply.abort_code == 0 ? 0xFFFFFFFFU : reply.abort_code;
    return;
  }
  if (want.read && reply.kind == SdoReplyKind::upload_segmented) {
    n.segmented = true;
    n.toggle = false;
    n.received = 0;
    send(sdo_upload_segment_request(n.id, false));
    n.sent_time = time;
    return;
  }
  const bool done =
      want.read ? reply.kind == SdoReplyKind::upload_ok : reply.kind == SdoReplyKind::download_ok;
  if (!done) return;
  n.awaiting = false;
  finish_step(n, reply, time);
}

void Cia402Drives::finish_step(Node& n, const SdoReply& reply, MonoTime now) noexcept {
  const SdoStep& done = n.steps[n.next_write];
  if (done.read && reply.kind == SdoReplyKind::upload_ok) {
    DriveIdentity& id = n.identity;
    switch (done.index == 0x1018 ? 0x1018 + done.sub : done.index) {
      case 0x1000:
        id.device_type = reply.value;
        if ((reply.value & 0xFFFF) != kDeviceProfile402) {
          n.abort_code = kNotCia402Device;  // step() fails the enable
          return;
        }
        break;
      case 0x1019:
        id.vendor_id = reply.value;
        break;
      case 0x101A:
        id.product_code = reply.value;
        break;
      case 0x101B:
        id.revision = reply.value;
        break;
      case 0x101C:
        id.serial = reply.value;
        break;
      case 0x1008: {
        // A short name comes expedited.
        const int size = reply.size == 0 ? 4 : reply.size;
        for (int i = 0; i < size; ++i) {
          id.name[static_cast<std::size_t>(i)] = static_cast<char>(reply.value >> (8 * i));
        }
        id.name[static_cast<std::size_t>(size)] = '\0';
        break;
      }
      default:
        break;
    }
  }
  // Next step at once: set-up takes round trips, not control cycles.
  ++n.next_write;
  n.attempts = 0;
  if (n.next_write < n.step_count) send_write(n, now);
}

bool Cia402Drives::is_host_frame(const CanFrame& f) const noexcept {
  if (f.extended) return false;
  if (f.id == 0x000) return true;  // NMT
  if (host_heartbeat_ &&
      f.id == kHeartbeatBase + static_cast<std::uint32_t>(config_.cia402.host_node))
    return true;
  for (const Node& n : nodes_) {
    if (f.id == kSdoRequestBase + static_cast<std::uint32_t>(n.id) ||
        f.id == kRpdo1Base + static_cast<std::uint32_t>(n.id))
      return true;
  }
  return false;
}

SendStatus Cia402Drives::idle() noexcept {
  SendStatus r = SendStatus::ok;
  for (Node& n : nodes_) {
    n.controlword = controlword::shutdown;
    if (n.phase == Phase::enabled) n.phase = Phase::power;
    r = worse(r, send(rpdo1(n.id, n.controlword, 0)));
  }
  return r;
}

SendStatus Cia402Drives::clear_errors() noexcept {
  SendStatus r = SendStatus::ok;
  for (std::size_t i = 0; i < 2; ++i) {
    Node& n = nodes_[i];
    r = worse(r, send(rpdo1(n.id, controlword::fault_reset, 0)));
    n.controlword = controlword::disable_voltage;
    n.abort_code = 0;
    if (n.phase == Phase::failed) n.phase = Phase::pre_operational;
    feedback_.wheels[i].fault = false;
    feedback_.wheels[i].fault_code = 0;
  }
  return r;
}

void Cia402Drives::handle_frame(const CanFrame& f) noexcept {
  if (f.extended || f.rtr) return;
  for (std::size_t i = 0; i < 2; ++i) {
    Node& n = nodes_[i];
    WheelFeedback& w = feedback_.wheels[i];
    SdoReply reply;
    if (decode_sdo_reply(f, n.id, reply)) {
      handle_sdo_reply(n, reply, f.time);
      return;
    }
    std::uint16_t statusword = 0;
    if (decode_tpdo1(f, n.id, statusword)) {
      n.power = decode_statusword(statusword);
      const bool faulted =
          n.power == PowerState::fault || n.power == PowerState::fault_reaction_active;
      if (faulted) {
        w.fault = true;
        w.status = AxisStatus::fault;
      } else if (n.power == PowerState::operation_enabled) {
        w.status = AxisStatus::enabled;
      } else {
        // On the way up while enabling; anything else means the drive dropped out by itself.
        w.status = n.phase == Phase::power ? AxisStatus::enabling : AxisStatus::idle;
      }
      return;
    }
    std::int32_t pos = 0, vel = 0;
    if (decode_tpdo2(f, n.id, pos, vel)) {
      w.position_mm = n.scale.to_wheel_mm(pos / config_.cia402.position_units_per_rev);
      w.velocity_mm_s = n.scale.to_wheel_mm_s(vel / config_.cia402.velocity_units_per_rev_s);
      w.has_odometry = true;
      w.odometry_time = f.time;
      return;
    }
    NmtState nmt_state = NmtState::boot_up;
    if (decode_heartbeat(f, n.id, nmt_state)) {
      w.has_heartbeat = true;
      w.heartbeat_time = f.time;
      // A boot-up message after set-up means the drive reset: its PDO mapping is gone.
      if (nmt_state == NmtState::boot_up && n.phase != Phase::pre_operational &&
          n.phase != Phase::configuring) {
        n.phase = Phase::pre_operational;
        n.power = PowerState::unknown;
        w.status = AxisStatus::idle;
      }
      return;
    }
    std::uint16_t code = 0;
    if (decode_emcy(f, n.id, code)) {
      if (code != 0) {  // 0x0000 is "error reset / no error"
        // The first code while latched is the cause; later ones (a heartbeat consumer firing
        // after the RPDO watchdog) are consequences.
        if (!w.fault || w.fault_code == 0) w.fault_code = code;
        w.fault = true;
        w.status = AxisStatus::fault;
      }
      return;
    }
  }
}

}  // namespace nav::can::cia402
