#pragma once
// DriveSupervisor: the safety rules of the drive side as a pure state machine (no I/O, no
// allocation). Each control cycle the caller polls the drives, calls step() with the time, the
// feedback and the result of the previous send, and does what the decision says.
//
//   starting ──(N zero cycles)──▶ enabling ──(both enabled, fresh odometry)──▶ running
//       │                            │                                          │
//       └──── fault, bus-off, send failures, timeouts, stale feedback ──────────┴──▶ stopped
//   any state ──request_shutdown()──▶ shutting_down (zero × M, then idle) ──▶ done
//
// stopped is latched: zero on both wheels every cycle, pose integration off, reason kept.

#include <array>
#include <cstdint>

#include "nav/drive/wheel_drives.hpp"

namespace nav::drive {

enum class SupervisorMode : int {
  starting = 0,       ///< sending zero before anything is enabled
  enabling = 1,       ///< zero setpoints while the drives go closed loop
  running = 2,        ///< controller setpoints go out
  stopped = 3,        ///< latched safe stop: zero on both wheels
  shutting_down = 4,  ///< zero a few times, then idle
  done = 5,           ///< drives idled; nothing more to send
};
const char* to_string(SupervisorMode mode);

enum class StopReason : int {
  none = 0,
  stale_odometry = 1,   ///< encoder feedback older than its limit
  stale_heartbeat = 2,  ///< heartbeat older than its limit
  drive_fault = 3,      ///< a drive reports an error
  drive_disarmed = 4,   ///< a drive left closed-loop control by itself (its watchdog, e-stop)
  bus_off = 5,          ///< controller bus-off or interface down
  device_lost = 6,      ///< adapter or socket gone
  send_failures = 7,    ///< too many consecutive setpoint sends failed
  enable_failed = 8,    ///< a drive refused to enable
  enable_timeout = 9,   ///< the drives did not reach closed loop in time
  shutdown = 10,        ///< requested (SIGINT/SIGTERM, end of run)
  /// A wheel's odometry jumped further than the wheel can travel, reported a speed beyond its
  /// limit, or was not finite (a drive that rebooted and counts from zero, a corrupted frame).
  implausible_odometry = 11,
};
const char* to_string(StopReason reason);

/// What the caller sends this cycle.
enum class DriveAction : int {
  send_zero = 0,             ///< zero velocity on both wheels
  send_zero_and_enable = 1,  ///< zero on both wheels, then WheelDrives::enable()
  send_setpoints = 2,        ///< the controller's setpoints
  idle = 3,                  ///< WheelDrives::idle()
  nothing = 4,               ///< done: send nothing
};
const char* to_string(DriveAction action);

struct SupervisorLimits {
  double odometry_stale_s = 0.03;
  double heartbeat_stale_s = 0.3;
  int max_send_failures = 3;
  int startup_zero_cycles = 2;
  int shutdown_zero_cycles = 2;
  double enable_timeout_s = 2.0;
  /// > 0: the wheels' top speed (mm/s). Odometry is implausible when a wheel's position moves
  /// further than 1.5 x this speed for the time between its stamps plus 0.1 s (late frames
  /// carry older positions), plus 10 mm, or its speed exceeds 1.5 x this, or either is not
  /// finite. 0: no plausibility check.
  double max_wheel_speed_mm_s = 0.0;
};

struct SupervisorInput {
  MonoTime now{};
  const DrivesFeedback* feedback = nullptr;
  SendStatus last_send = SendStatus::ok;  ///< result of the previous cycle's setpoint send
  EnableStatus enable_status = EnableStatus::in_progress;  ///< last enable() result
};

struct SupervisorDecision {
  SupervisorMode mode = SupervisorMode::starting;
  DriveAction action = DriveAction::send_zero;
  bool integrate_pose = false;  ///< odometry is trustworthy this cycle
  StopReason reason = StopReason::none;
  int wheel = -1;  ///< 0 left, 1 right: the wheel that caused the stop, -1 for the bus / both
};

class DriveSupervisor {
 public:
  explicit DriveSupervisor(const SupervisorLimits& limits) : limits_(limits) {}

  SupervisorDecision step(const SupervisorInput& input) noexcept;

  /// From the next step on: zero shutdown_zero_cycles times, idle, done. Safe from any state
  /// (call from the main loop after a signal handler set a flag).
  void request_shutdown() noexcept { shutdown_requested_ = true; }

  SupervisorMode mode() const { return mode_; }
  StopReason reason() const { return reason_; }
  int consecutive_send_failures() const { return send_failures_; }

 private:
  SupervisorDecision stop(StopReason why, int wheel) noexcept;
  SupervisorDecision decide(DriveAction action, bool integrate) const noexcept;
  /// The first problem found in the feedback, checked in order of severity.
  StopReason check(const SupervisorInput& in, bool require_enabled, bool require_fresh,
                   int& wheel) const noexcept;

  SupervisorLimits limits_;
  SupervisorMode mode_ = SupervisorMode::starting;
  StopReason reason_ = StopReason::none;
  int stop_wheel_ = -1;
  int cycles_in_mode_ = 0;
  int send_failures_ = 0;
  bool shutdown_requested_ = false;
  bool first_step_ = true;
  MonoTime enable_start_{};
  /// The odometry seen at the previous step, per wheel (plausibility of the next).
  struct LastOdometry {
    bool seen = false;
    double position_mm = 0.0;
    MonoTime time{};
  };
  std::array<LastOdometry, 2> last_odometry_{};
  /// The first wheel whose odometry changed implausibly since the last step, or -1; updates
  /// last_odometry_.
  int implausible_wheel(const DrivesFeedback& feedback) noexcept;
};

}  // namespace nav::drive
