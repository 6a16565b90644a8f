#pragma once
// Time for the run loop: simulated (each cycle advances the robot model one period), real
// (sleep until the next period on the monotonic clock) or replayed (the recorded cycles of a
// log). The loop asks now() at the start of a cycle and next_cycle() at its end.

#include "nav/drive/time.hpp"

namespace nav::run {

class CycleClock {
 public:
  virtual ~CycleClock() = default;
  virtual drive::MonoTime now() = 0;
  virtual void next_cycle(double cycle_s) = 0;
};

}  // namespace nav::run
