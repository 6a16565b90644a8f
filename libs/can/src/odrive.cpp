#include "nav/can/odrive.hpp"

#include <bit>
#include <cmath>

#include "nav/core/error.hpp"

namespace nav::can::odrive {
namespace {

void put_u32(CanFrame& f, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) f.data[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_f32(CanFrame& f, std::size_t at, float v) {
  // −0.0f (a zero setpoint times a −1 sign) goes out as +0: the same stop, the bytes a
  // reader of the bus (or a byte-for-byte test vector) expects for zero.
  if (v == 0.0f) v = 0.0f;
  put_u32(f, at, std::bit_cast<std::uint32_t>(v));
}
std::uint32_t get_u32(const CanFrame& f, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{f.data[at + i]} << (8 * i);
  return v;
}
float get_f32(const CanFrame& f, std::size_t at) { return std::bit_cast<float>(get_u32(f, at)); }

CanFrame frame(int node, Command cmd, std::uint8_t dlc) {
  CanFrame f;
  f.id = arbitration_id(node, cmd);
  f.dlc = dlc;
  return f;
}

bool is(const CanFrame& f, Command cmd, std::uint8_t min_dlc) {
  return !f.extended && !f.rtr && command_of(f.id) == static_cast<std::uint32_t>(cmd) &&
         f.dlc >= min_dlc;
}

}  // namespace

CanFrame set_input_vel(int node, float vel_rev_s, float torque_ff_nm) {
  CanFrame f = frame(node, Command::set_input_vel, 8);
  put_f32(f, 0, vel_rev_s);
  put_f32(f, 4, torque_ff_nm);
  return f;
}

CanFrame set_axis_state(int node, AxisState state) {
  CanFrame f = frame(node, Command::set_axis_state, 4);
  put_u32(f, 0, static_cast<std::uint32_t>(state));
  return f;
}

CanFrame set_controller_mode(int node, ControlMode control, InputMode input) {
  CanFrame f = frame(node, Command::set_controller_mode, 8);
  put_u32(f, 0, static_cast<std::uint32_t>(control));
  put_u32(f, 4, static_cast<std::uint32_t>(input));
  return f;
}

CanFrame clear_errors(int node) {
  // Firmware 0.6 reads byte 0 as "identify" (blink); 0.5 ignores the payload.
  return frame(node, Command::clear_errors, 1);
}

CanFrame request_encoder_estimates(int node) {
  CanFrame f = frame(node, Command::get_encoder_estimates, 8);
  f.rtr = true;
  return f;
}

bool decode_heartbeat(const CanFrame& f, Heartbeat& out) {
  if (!is(f, Command::heartbeat, 5)) return false;
  out.axis_error = get_u32(f, 0);
  out.axis_state = static_cast<AxisState>(f.data[4]);
  out.procedure_result = f.dlc > 5 ? f.data[5] : 0;
  out.trajectory_done = f.dlc > 6 && (f.data[6] & 1) != 0;
  return true;
}

bool decode_encoder_estimates(const CanFrame& f, EncoderEstimates& out) {
  if (!is(f, Command::get_encoder_estimates, 8)) return false;
  const float pos_rev = get_f32(f, 0), vel_rev_s = get_f32(f, 4);
  if (!std::isfinite(pos_rev) || !std::isfinite(vel_rev_s)) return false;
  out.pos_rev = pos_rev;
  out.vel_rev_s = vel_rev_s;
  return true;
}

CanFrame heartbeat_frame(int node, const Heartbeat& hb) {
  CanFrame f = frame(node, Command::heartbeat, 8);
  put_u32(f, 0, hb.axis_error);
  f.data[4] = static_cast<std::uint8_t>(hb.axis_state);
  f.data[5] = hb.procedure_result;
  f.data[6] = hb.trajectory_done ? 1 : 0;
  return f;
}

CanFrame encoder_estimates_frame(int node, const EncoderEstimates& est) {
  CanFrame f = frame(node, Command::get_encoder_estimates, 8);
  put_f32(f, 0, est.pos_rev);
  put_f32(f, 4, est.vel_rev_s);
  return f;
}

bool decode_set_input_vel(const CanFrame& f, float& vel_rev_s, float& torque_ff_nm) {
  if (!is(f, Command::set_input_vel, 4)) return false;
  vel_rev_s = get_f32(f, 0);
  torque_ff_nm = f.dlc >= 8 ? get_f32(f, 4) : 0.0f;
  return true;
}

bool decode_set_axis_state(const CanFrame& f, AxisState& state) {
  if (!is(f, Command::set_axis_state, 4)) return false;
  state = static_cast<AxisState>(get_u32(f, 0));
  return true;
}

bool decode_set_controller_mode(const CanFrame& f, ControlMode& control, InputMode& input) {
  if (!is(f, Command::set_controller_mode, 8)) return false;
  control = static_cast<ControlMode>(get_u32(f, 0));
  input = static_cast<InputMode>(get_u32(f, 4));
  return true;
}

OdriveDrives::OdriveDrives(Bus& bus, const DriveConfig& config)
    : BusWheelDrives(bus), config_(config) {
  for (std::size_t i = 0; i < 2; ++i) {
    const int node = config.drives[i].node;
    if (node < 0 || node > kMaxNode) {
      throw Error("ODrive node id " + std::to_string(node) + " out of range 0.." +
                  std::to_string(kMaxNode));
    }
    scales_[i] = make_wheel_scale(config.wheel, config.drives[i].sign);
  }
  if (config.drives[0].node == config.drives[1].node) {
    throw Error("ODrive left and right wheels share node id " +
                std::to_string(config.drives[0].node));
  }
}

SendStatus OdriveDrives::send_velocity(double left_mm_s, double right_mm_s) noexcept {
  const double mm_s[2] = {left_mm_s, right_mm_s};
  SendStatus result = SendStatus::ok;
  for (std::size_t i = 0; i < 2; ++i) {
    const double rev_s = std::isfinite(mm_s[i]) ? scales_[i].to_motor_rev_s(mm_s[i]) : 0.0;
    result = worse(result, send(set_input_vel(config_.drives[i].node, static_cast<float>(rev_s))));
  }
  return result;
}

EnableStatus OdriveDrives::enable(MonoTime now) noexcept {
  bool all_enabled = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const WheelFeedback& w = feedback_.wheels[i];
    if (w.fault) return EnableStatus::failed;
    all_enabled = all_enabled && w.status == AxisStatus::enabled;
  }
  if (all_enabled) return EnableStatus::enabled;
  // A lost request (dropped frame) is repeated; closed loop is idempotent on the drive.
  if (!enable_requested_ ||
      now - last_enable_request_ >= from_seconds(config_.odrive.enable_retry_s)) {
    const auto input = config_.odrive.input_mode == OdriveInputMode::vel_ramp
                           ? InputMode::vel_ramp
                           : InputMode::passthrough;
    for (std::size_t i = 0; i < 2; ++i) {
      if (feedback_.wheels[i].status == AxisStatus::enabled) continue;
      const int node = config_.drives[i].node;
      send(set_controller_mode(node, ControlMode::velocity, input));
      send(set_axis_state(node, AxisState::closed_loop_control));
      if (feedback_.wheels[i].status != AxisStatus::fault) {
        feedback_.wheels[i].status = AxisStatus::enabling;
      }
    }
    enable_requested_ = true;
    last_enable_request_ = now;
  }
  return EnableStatus::in_progress;
}

bool OdriveDrives::is_host_frame(const CanFrame& f) const noexcept {
  if (f.extended) return false;
  const int node = node_of(f.id);
  if (node != config_.drives[0].node && node != config_.drives[1].node) return false;
  if (f.rtr) return true;  // encoder estimate requests
  switch (static_cast<Command>(f.id & 0x1F)) {
    case Command::set_axis_state:
    case Command::set_controller_mode:
    case Command::set_input_vel:
    case Command::clear_errors:
    case Command::estop:
      return true;
    default:
      return false;
  }
}

SendStatus OdriveDrives::idle() noexcept {
  enable_requested_ = false;
  SendStatus r = SendStatus::ok;
  for (std::size_t i = 0; i < 2; ++i) {
    r = worse(r, send(set_axis_state(config_.drives[i].node, AxisState::idle)));
  }
  return r;
}

SendStatus OdriveDrives::clear_errors() noexcept {
  SendStatus r = SendStatus::ok;
  for (std::size_t i = 0; i < 2; ++i)
    r = worse(r, send(odrive::clear_errors(config_.drives[i].node)));
  return r;
}

void OdriveDrives::handle_frame(const CanFrame& f) noexcept {
  if (f.extended || f.rtr) return;
  const int node = node_of(f.id);
  for (std::size_t i = 0; i < 2; ++i) {
    if (config_.drives[i].node != node) continue;
    WheelFeedback& w = feedback_.wheels[i];
    Heartbeat hb;
    EncoderEstimates est;
    if (decode_heartbeat(f, hb)) {
      heartbeats_[i] = hb;
      w.has_heartbeat = true;
      w.heartbeat_time = f.time;
      w.fault = hb.axis_error != 0;
      w.fault_code = hb.axis_error;
      if (w.fault) {
        w.status = AxisStatus::fault;
      } else if (hb.axis_state == AxisState::closed_loop_control) {
        w.status = AxisStatus::enabled;
      } else if (w.status != AxisStatus::enabling || !enable_requested_) {
        w.status = AxisStatus::idle;
      }
    } else if (decode_encoder_estimates(f, est)) {
      w.has_odometry = true;
      w.odometry_time = f.time;
      w.position_mm = scales_[i].to_wheel_mm(est.pos_rev);
      w.velocity_mm_s = scales_[i].to_wheel_mm_s(est.vel_rev_s);
    }
  }
}

}  // namespace nav::can::odrive
