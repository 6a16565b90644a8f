#include "nav/drive/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace nav::drive {

const char* to_string(SupervisorMode mode) {
  switch (mode) {
    case SupervisorMode::starting:
      return "starting";
    case SupervisorMode::enabling:
      return "enabling";
    case SupervisorMode::running:
      return "running";
    case SupervisorMode::stopped:
      return "stopped";
    case SupervisorMode::shutting_down:
      return "shutting_down";
    case SupervisorMode::done:
      return "done";
  }
  return "?";
}

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none:
      return "none";
    case StopReason::stale_odometry:
      return "stale odometry";
    case StopReason::stale_heartbeat:
      return "stale heartbeat";
    case StopReason::drive_fault:
      return "drive fault";
    case StopReason::drive_disarmed:
      return "drive disarmed";
    case StopReason::bus_off:
      return "bus off";
    case StopReason::device_lost:
      return "bus device lost";
    case StopReason::send_failures:
      return "repeated send failures";
    case StopReason::enable_failed:
      return "enable failed";
    case StopReason::enable_timeout:
      return "enable timeout";
    case StopReason::shutdown:
      return "shutdown";
    case StopReason::implausible_odometry:
      return "implausible odometry";
  }
  return "?";
}

const char* to_string(DriveAction action) {
  switch (action) {
    case DriveAction::send_zero:
      return "send_zero";
    case DriveAction::send_zero_and_enable:
      return "send_zero_and_enable";
    case DriveAction::send_setpoints:
      return "send_setpoints";
    case DriveAction::idle:
      return "idle";
    case DriveAction::nothing:
      return "nothing";
  }
  return "?";
}

SupervisorDecision DriveSupervisor::decide(DriveAction action, bool integrate) const noexcept {
  SupervisorDecision d;
  d.mode = mode_;
  d.action = action;
  d.integrate_pose = integrate;
  d.reason = reason_;
  d.wheel = stop_wheel_;
  return d;
}

SupervisorDecision DriveSupervisor::stop(StopReason why, int wheel) noexcept {
  mode_ = SupervisorMode::stopped;
  reason_ = why;
  stop_wheel_ = wheel;
  cycles_in_mode_ = 0;
  return decide(DriveAction::send_zero, false);
}

StopReason DriveSupervisor::check(const SupervisorInput& in, bool require_enabled,
                                  bool require_fresh, int& wheel) const noexcept {
  wheel = -1;
  const DrivesFeedback& fb = *in.feedback;
  if (fb.bus.device_lost) return StopReason::device_lost;
  if (fb.bus.bus_off) return StopReason::bus_off;
  for (int i = 0; i < 2; ++i) {
    if (fb.wheels[i].fault) {
      wheel = i;
      return StopReason::drive_fault;
    }
  }
  if (send_failures_ >= limits_.max_send_failures) return StopReason::send_failures;
  if (!require_fresh) return StopReason::none;
  for (int i = 0; i < 2; ++i) {
    const WheelFeedback& w = fb.wheels[i];
    if (!w.has_heartbeat || seconds(in.now - w.heartbeat_time) > limits_.heartbeat_stale_s) {
      wheel = i;
      return StopReason::stale_heartbeat;
    }
  }
  for (int i = 0; i < 2; ++i) {
    const WheelFeedback& w = fb.wheels[i];
    if (!w.has_odometry || seconds(in.now - w.odometry_time) > limits_.odometry_stale_s) {
      wheel = i;
      return StopReason::stale_odometry;
    }
  }
  if (require_enabled) {
    for (int i = 0; i < 2; ++i) {
      if (fb.wheels[i].status != AxisStatus::enabled) {
        wheel = i;
        return StopReason::drive_disarmed;
      }
    }
  }
  return StopReason::none;
}

int DriveSupervisor::implausible_wheel(const DrivesFeedback& fb) noexcept {
  int bad = -1;
  const double v_max = limits_.max_wheel_speed_mm_s;
  for (int i = 0; i < 2; ++i) {
    const WheelFeedback& w = fb.wheels[i];
    LastOdometry& last = last_odometry_[i];
    if (!w.has_odometry) continue;
    if (last.seen && w.odometry_time == last.time && w.position_mm == last.position_mm) continue;
    if (!std::isfinite(w.position_mm) || !std::isfinite(w.velocity_mm_s) ||
        std::abs(w.velocity_mm_s) > 1.5 * v_max) {
      if (bad < 0) bad = i;
    } else if (last.seen) {
      const double dt_s = std::max(0.0, seconds(w.odometry_time - last.time));
      // A late frame is stamped when it arrives but carries an older position: allow 0.1 s.
      if (std::abs(w.position_mm - last.position_mm) > 1.5 * v_max * (dt_s + 0.1) + 10.0 &&
          bad < 0) {
        bad = i;
      }
    }
    last = {true, w.position_mm, w.odometry_time};
  }
  return bad;
}

SupervisorDecision DriveSupervisor::step(const SupervisorInput& in) noexcept {
  // The previous cycle's send result; the very first step has sent nothing yet.
  if (!first_step_ && mode_ != SupervisorMode::done) {
    send_failures_ = in.last_send == SendStatus::ok ? 0 : send_failures_ + 1;
  }
  first_step_ = false;

  if (shutdown_requested_ && mode_ != SupervisorMode::shutting_down &&
      mode_ != SupervisorMode::done) {
    if (mode_ != SupervisorMode::stopped) reason_ = StopReason::shutdown;
    mode_ = SupervisorMode::shutting_down;
    cycles_in_mode_ = 0;
  }

  // Odometry plausibility, tracked in every mode (the first running cycle compares with what
  // was seen while enabling) and enforced while running, when the pose integrates.
  const bool plausibility = limits_.max_wheel_speed_mm_s > 0.0 && in.feedback != nullptr;
  const int bad_wheel = plausibility ? implausible_wheel(*in.feedback) : -1;

  int wheel = -1;
  switch (mode_) {
    case SupervisorMode::starting: {
      const StopReason r = check(in, false, false, wheel);
      if (r != StopReason::none) return stop(r, wheel);
      if (++cycles_in_mode_ < limits_.startup_zero_cycles)
        return decide(DriveAction::send_zero, false);
      mode_ = SupervisorMode::enabling;
      cycles_in_mode_ = 0;
      enable_start_ = in.now;
      // This cycle still sends zero only: the last of the start-up zeros.
      return decide(DriveAction::send_zero, false);
    }
    case SupervisorMode::enabling: {
      const StopReason r = check(in, false, false, wheel);
      if (r != StopReason::none) return stop(r, wheel);
      if (in.enable_status == EnableStatus::failed) return stop(StopReason::enable_failed, -1);
      if (in.enable_status == EnableStatus::enabled) {
        int w = -1;
        const StopReason fresh = check(in, true, true, w);
        if (fresh == StopReason::none) {
          mode_ = SupervisorMode::running;
          cycles_in_mode_ = 0;
          return decide(DriveAction::send_setpoints, true);
        }
      }
      if (seconds(in.now - enable_start_) > limits_.enable_timeout_s) {
        return stop(StopReason::enable_timeout, -1);
      }
      return decide(DriveAction::send_zero_and_enable, false);
    }
    case SupervisorMode::running: {
      const StopReason r = check(in, true, true, wheel);
      if (r != StopReason::none) return stop(r, wheel);
      if (plausibility && bad_wheel >= 0) return stop(StopReason::implausible_odometry, bad_wheel);
      return decide(DriveAction::send_setpoints, true);
    }
    case SupervisorMode::stopped:
      return decide(DriveAction::send_zero, false);
    case SupervisorMode::shutting_down: {
      if (cycles_in_mode_ < limits_.shutdown_zero_cycles) {
        ++cycles_in_mode_;
        return decide(DriveAction::send_zero, false);
      }
      mode_ = SupervisorMode::done;
      return decide(DriveAction::idle, false);
    }
    case SupervisorMode::done:
      return decide(DriveAction::nothing, false);
  }
  return decide(DriveAction::send_zero, false);
}

}  // namespace nav::drive
