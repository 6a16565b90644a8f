#include "nav/run/realtime_clock.hpp"

#include <cerrno>
#include <ctime>

namespace nav::run {

bool sleep_until(drive::MonoTime deadline) {
  // libstdc++'s steady_clock is CLOCK_MONOTONIC: its epoch is the kernel's.
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch()).count();
  if (ns <= 0) return true;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  for (;;) {
    const int rc = ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return true;
    if (rc == EINTR) return false;
    return true;  // EINVAL cannot happen with a valid time; do not spin
  }
}

RealtimeClock::RealtimeClock() : deadline_(drive::MonoClock::now()) {}

drive::MonoTime RealtimeClock::now() {
  const drive::MonoTime t = drive::MonoClock::now();
  if (!started_) {  // the schedule starts with the first cycle, not at construction
    started_ = true;
    deadline_ = t;
  }
  return t;
}

void RealtimeClock::next_cycle(double cycle_s) {
  const drive::Duration period = drive::from_seconds(cycle_s);
  deadline_ += period;
  const drive::MonoTime t = drive::MonoClock::now();
  if (t >= deadline_) {
    const double late = drive::seconds(t - deadline_);
    if (late > worst_lateness_s_) worst_lateness_s_ = late;
    if (t - deadline_ >= period) {
      ++overruns_;
      deadline_ = t;  // restart the schedule: run now, next one a period from now
    }
    return;
  }
  (void)sleep_until(deadline_);
}

}  // namespace nav::run
