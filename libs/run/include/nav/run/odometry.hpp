#pragma once
// The wheel encoders as the pose filter takes them: each cycle's wheel travel from the drives'
// absolute readings (estimate::PoseFilter integrates it and grows its uncertainty with it).

namespace nav::run {

struct WheelTravel_mm {
  double left = 0.0;
  double right = 0.0;
};

class WheelTravel {
 public:
  /// The travel since the previous reading; the first reading only anchors (0, 0).
  WheelTravel_mm update(double left_mm, double right_mm) {
    const WheelTravel_mm d =
        anchored_ ? WheelTravel_mm{left_mm - left_mm_, right_mm - right_mm_} : WheelTravel_mm{};
    hold(left_mm, right_mm);
    return d;
  }
  /// Re-anchors on the current readings without travel (pose integration is off while the
  /// feedback is not trusted: a rebooted drive's jump is never integrated).
  void hold(double left_mm, double right_mm) {
    left_mm_ = left_mm;
    right_mm_ = right_mm;
    anchored_ = true;
  }

 private:
  double left_mm_ = 0.0, right_mm_ = 0.0;
  bool anchored_ = false;
};

}  // namespace nav::run
