#pragma once
// What nav-run does with the drives every control cycle, in one place: ask the supervisor, then
// send zero / enable / the controller's setpoints / idle as it decides. Keeps the safety rules
// out of the controller and identical for every bus and protocol.

#include <memory>

#include "nav/can/drive_config.hpp"
#include "nav/can/supervisor.hpp"
#include "nav/can/wheel_drives.hpp"

namespace nav::can {

/// The protocol the configuration names, over `bus` (which must outlive it). Throws nav::Error
/// for an invalid configuration.
std::unique_ptr<WheelDrives> make_wheel_drives(Bus& bus, const DriveConfig& config);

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

  /// One control cycle at `now` with the controller's wheel setpoints (used only when the
  /// supervisor allows). Call after WheelDrives::poll. Never throws, never allocates.
  CycleReport cycle(MonoTime now, double left_mm_s, double right_mm_s) noexcept;

  /// Zero twice, idle, done: from the next cycle on (signal handlers set a flag; the loop calls
  /// this).
  void request_shutdown() noexcept { supervisor_.request_shutdown(); }

  bool done() const { return supervisor_.mode() == SupervisorMode::done; }
  bool stopped() const { return supervisor_.mode() == SupervisorMode::stopped; }
  const DriveSupervisor& supervisor() const { return supervisor_; }
  const DrivesFeedback& feedback() const { return drives_.feedback(); }

 private:
  WheelDrives& drives_;
  DriveSupervisor supervisor_;
  SendStatus last_send_ = SendStatus::ok;
  EnableStatus last_enable_ = EnableStatus::in_progress;
};

}  // namespace nav::can
