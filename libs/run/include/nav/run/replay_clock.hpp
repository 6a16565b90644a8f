#pragma once
// Time for the run loop replaying a recorded log (nav-run --bus log:FILE): the cycles follow
// the recorded ones on the log's own clock, so a replay reproduces the recorded run's commands
// whatever the machine's load (LogReplayBus::step_by_cycles).

#include "nav/can/candump_log.hpp"
#include "nav/can/wheel_drives.hpp"
#include "nav/run/cycle_clock.hpp"

namespace nav::run {

class ReplayClock final : public CycleClock {
 public:
  /// Switches `bus` to stepped replay; `drives` (on that bus) tell the host's own frames.
  ReplayClock(can::LogReplayBus& bus, const can::BusWheelDrives& drives) : bus_(bus) {
    bus_.step_by_cycles(
        [](const void* context, const can::CanFrame& frame) {
          return static_cast<const can::BusWheelDrives*>(context)->is_host_frame(frame);
        },
        &drives);
  }
  can::MonoTime now() override { return bus_.begin_cycle(); }
  void next_cycle(double cycle_s) override { bus_.end_cycle(cycle_s); }

 private:
  can::LogReplayBus& bus_;
};

}  // namespace nav::run
