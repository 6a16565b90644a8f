#pragma once
// The drive side of ODrive CAN Simple, for simulated drives (nav-sim, tests): obeys
// Set_Axis_State / Set_Controller_Mode / Set_Input_Vel / Clear_Errors, answers encoder RTRs,
// sends heartbeat and encoder estimates at their rates, and has the ODrive's command watchdog
// (no setpoint for watchdog_s → axis_error WATCHDOG_TIMER_EXPIRED, IDLE). The motor physics is
// the caller's: it reads velocity_setpoint_rev_s() and reports set_measured().

#include "nav/can/bus.hpp"
#include "nav/can/odrive.hpp"

namespace nav::can::odrive {

constexpr std::uint32_t kErrorWatchdogTimerExpired = 0x800;

struct SimulatedAxisOptions {
  int node = 0;
  double heartbeat_period_s = 0.1;
  double encoder_period_s = 0.01;
  double watchdog_s = 0.1;  ///< 0 disables the watchdog
};

class SimulatedAxis {
 public:
  explicit SimulatedAxis(const SimulatedAxisOptions& options) : options_(options) {}

  /// Applies one received frame (frames of other nodes are ignored). Returns true if it was for
  /// this axis.
  bool handle(const CanFrame& frame, MonoTime now, Bus& bus) noexcept;

  /// Runs the watchdog and sends what is due. Call often (every simulation step).
  void update(MonoTime now, Bus& bus) noexcept;

  /// The velocity the motor controller is asked for: the setpoint in closed loop, else 0.
  double velocity_setpoint_rev_s() const noexcept {
    return state_ == AxisState::closed_loop_control ? setpoint_rev_s_ : 0.0;
  }
  void set_measured(double pos_rev, double vel_rev_s) noexcept {
    pos_rev_ = pos_rev - boot_pos_rev_;  // the encoder counts from where the drive booted
    vel_rev_s_ = vel_rev_s;
    raw_pos_rev_ = pos_rev;
  }
  /// Injects an axis error (fault tests); the axis goes IDLE like a real ODrive.
  void raise_error(std::uint32_t axis_error) noexcept {
    axis_error_ |= axis_error;
    state_ = AxisState::idle;
  }

  /// A reset (brown-out, firmware watchdog): IDLE, errors cleared, setpoint 0, the encoder
  /// position counts from zero again, and a heartbeat goes out on the next update().
  void reboot() noexcept {
    state_ = AxisState::idle;
    axis_error_ = 0;
    setpoint_rev_s_ = 0.0;
    boot_pos_rev_ = raw_pos_rev_;
    pos_rev_ = 0.0;
    started_ = false;
  }

  AxisState state() const noexcept { return state_; }
  std::uint32_t axis_error() const noexcept { return axis_error_; }
  bool silent = false;  ///< stop transmitting (a dead drive or a cut cable)

 private:
  SimulatedAxisOptions options_;
  AxisState state_ = AxisState::idle;
  std::uint32_t axis_error_ = 0;
  double setpoint_rev_s_ = 0.0;
  double pos_rev_ = 0.0;
  double vel_rev_s_ = 0.0;
  double raw_pos_rev_ = 0.0;
  double boot_pos_rev_ = 0.0;
  bool started_ = false;
  MonoTime last_setpoint_{};
  MonoTime next_heartbeat_{};
  MonoTime next_encoder_{};
};

}  // namespace nav::can::odrive
