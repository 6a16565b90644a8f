#include "nav/can/odrive_sim.hpp"

#include <cmath>

namespace nav::can::odrive {

bool SimulatedAxis::handle(const CanFrame& f, MonoTime now, Bus& bus) noexcept {
  if (f.extended || node_of(f.id) != options_.node) return false;
  float vel = 0.0f;
  float torque = 0.0f;
  AxisState requested = AxisState::undefined;
  ControlMode control = ControlMode::velocity;
  InputMode input = InputMode::passthrough;
  if (f.rtr && command_of(f.id) == static_cast<std::uint32_t>(Command::get_encoder_estimates)) {
    if (!silent) {
      bus.try_send(encoder_estimates_frame(
          options_.node, {static_cast<float>(pos_rev_), static_cast<float>(vel_rev_s_)}));
    }
  } else if (decode_set_input_vel(f, vel, torque)) {
    // A non-finite setpoint (a corrupted frame) is ignored rather than passed to the motor.
    if (std::isfinite(vel)) setpoint_rev_s_ = vel;
    last_setpoint_ = now;
  } else if (decode_set_axis_state(f, requested)) {
    // Like the firmware: closed loop is refused while an error is latched.
    if (requested == AxisState::closed_loop_control && axis_error_ == 0) {
      state_ = AxisState::closed_loop_control;
      last_setpoint_ = now;  // the watchdog starts counting from arming
    } else if (requested == AxisState::idle) {
      state_ = AxisState::idle;
    }
  } else if (decode_set_controller_mode(f, control, input)) {
    // Velocity control is the only mode simulated.
  } else if (!f.rtr && command_of(f.id) == static_cast<std::uint32_t>(Command::clear_errors)) {
    axis_error_ = 0;
  } else {
    return false;
  }
  return true;
}

void SimulatedAxis::update(MonoTime now, Bus& bus) noexcept {
  if (!started_) {
    started_ = true;
    next_heartbeat_ = now;
    next_encoder_ = now;
  }
  if (options_.watchdog_s > 0.0 && state_ == AxisState::closed_loop_control &&
      now - last_setpoint_ > from_seconds(options_.watchdog_s)) {
    raise_error(kErrorWatchdogTimerExpired);
  }
  if (silent) return;
  if (now >= next_heartbeat_) {
    Heartbeat hb;
    hb.axis_error = axis_error_;
    hb.axis_state = state_;
    bus.try_send(heartbeat_frame(options_.node, hb));
    next_heartbeat_ += from_seconds(options_.heartbeat_period_s);
    if (next_heartbeat_ < now) next_heartbeat_ = now + from_seconds(options_.heartbeat_period_s);
  }
  if (options_.encoder_period_s > 0.0 && now >= next_encoder_) {
    bus.try_send(encoder_estimates_frame(
        options_.node, {static_cast<float>(pos_rev_), static_cast<float>(vel_rev_s_)}));
    next_encoder_ += from_seconds(options_.encoder_period_s);
    if (next_encoder_ < now) next_encoder_ = now + from_seconds(options_.encoder_period_s);
  }
}

}  // namespace nav::can::odrive
