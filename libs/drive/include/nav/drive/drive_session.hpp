#pragma once
// What nav-run does with the drives every control cycle, in one place: ask the supervisor, then
// send zero / enable / the controller's setpoints / idle as it decides. Keeps the safety rules
// out of the controller and identical for every bus, protocol and the simulated robot.
//
// A cycle is two calls around the controller: decide() (after WheelDrives::poll) says what the
// supervisor allows and whether the odometry may be integrated; apply() sends what it decided,
// the controller's setpoints only when running. cycle() is both at once.

#include "nav/drive/supervisor.hpp"
#include "nav/drive/wheel_drives.hpp"

namespace nav::drive {

struct CycleReport {
  SupervisorDecision decision;
  SendStatus send = SendStatus::ok;  ///< result of this cycle's send (ok when nothing was sent)
  double sent_left_mm_s = 0.0;       ///< what went to the wheels this cycle
  double sent_right_mm_s = 0.0;
};

class DriveSession {
 public:
  DriveSession(WheelDrives& drives, const SupervisorLimits& limits)
      : drives_(drives), supervisor_(limits) {}

  /// The supervisor's decision for the cycle at `now`, from the feedback as last polled and the
  /// previous cycle's send. Never throws, never allocates.
  const SupervisorDecision& decide(MonoTime now) noexcept;

  /// Sends what this cycle's decision allows: the setpoints only when it says send_setpoints,
  /// zero (and the enable step) while starting, enabling or stopped, idle when shutting down.
  CycleReport apply(double left_mm_s, double right_mm_s) noexcept;

  /// decide() then apply(). Call after WheelDrives::poll.
  CycleReport cycle(MonoTime now, double left_mm_s, double right_mm_s) noexcept {
    decide(now);
    return apply(left_mm_s, right_mm_s);
  }

  /// Zero twice, idle, done: from the next cycle on (signal handlers set a flag; the loop calls
  /// this).
  void request_shutdown() noexcept { supervisor_.request_shutdown(); }

  bool done() const { return supervisor_.mode() == SupervisorMode::done; }
  bool stopped() const { return supervisor_.mode() == SupervisorMode::stopped; }
  const DriveSupervisor& supervisor() const { return supervisor_; }
  const DrivesFeedback& feedback() const { return drives_.feedback(); }
  WheelDrives& drives() { return drives_; }

 private:
  WheelDrives& drives_;
  DriveSupervisor supervisor_;
  SupervisorDecision decision_{};
  MonoTime now_{};
  SendStatus last_send_ = SendStatus::ok;
  EnableStatus last_enable_ = EnableStatus::in_progress;
};

}  // namespace nav::drive
