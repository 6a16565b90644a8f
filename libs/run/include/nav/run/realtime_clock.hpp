#pragma once
// Real time for the run loop on a real bus (nav-run --bus socketcan:/slcan:/udp:/log:): each
// cycle starts on a fixed schedule of the monotonic clock (clock_nanosleep with TIMER_ABSTIME,
// so the period does not drift by the cycle's own computation time). A late cycle starts the
// next one at once; a cycle later than a whole period restarts the schedule from now (no burst
// of catch-up cycles). A signal wakes the sleep early so the loop sees its flag at once.

#include "nav/drive/time.hpp"
#include "nav/run/cycle_clock.hpp"

namespace nav::run {

class RealtimeClock final : public CycleClock {
 public:
  RealtimeClock();
  drive::MonoTime now() override;
  void next_cycle(double cycle_s) override;

  /// Cycles that started more than one period late (the schedule was restarted).
  int overruns() const { return overruns_; }
  /// The latest a cycle started after its scheduled time (s).
  double worst_lateness_s() const { return worst_lateness_s_; }

 private:
  drive::MonoTime deadline_;
  bool started_ = false;
  int overruns_ = 0;
  double worst_lateness_s_ = 0.0;
};

/// Sleeps until `deadline` on CLOCK_MONOTONIC (the clock of drive::MonoClock). Returns false when
/// a signal interrupted the sleep.
bool sleep_until(drive::MonoTime deadline);

}  // namespace nav::run
