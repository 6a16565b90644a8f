#pragma once
// Time on the monotonic clock: every frame, feedback and measurement is stamped with it, so ages
// (stale odometry, watchdogs, late measurements) never jump with the wall clock.

#include <chrono>

namespace nav::drive {

using MonoClock = std::chrono::steady_clock;
using MonoTime = MonoClock::time_point;
using Duration = std::chrono::nanoseconds;

/// Seconds as a double, for ages and logs.
inline double seconds(Duration d) { return std::chrono::duration<double>(d).count(); }
inline Duration from_seconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

}  // namespace nav::drive
