#pragma once
// The simulated robot behind the same seam the CAN drives use (nav::can::WheelDrives): setpoints
// go to the robot model, encoder travel and wheel speeds come back stamped with the model's
// clock. `nav-run --bus sim` drives it in-process; nav-sim puts it behind a real protocol.

#include "nav/can/wheel_drives.hpp"
#include "nav/sim/robot_model.hpp"

namespace nav::sim {

/// The model's time on the monotonic-clock type the drive layer uses.
inline can::MonoTime model_time(const RobotModel& model) {
  return can::MonoTime{} + can::from_seconds(model.time_s());
}

class SimDrives final : public can::WheelDrives {
 public:
  explicit SimDrives(RobotModel& model) : model_(model) {}

  can::SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept override {
    if (!armed_) return can::SendStatus::ok;  // an idle axis ignores setpoints
    model_.command(left_mm_s, right_mm_s);
    return can::SendStatus::ok;
  }
  can::EnableStatus enable(can::MonoTime) noexcept override {
    armed_ = true;
    return can::EnableStatus::enabled;
  }
  can::SendStatus idle() noexcept override {
    model_.command(0.0, 0.0);
    armed_ = false;
    return can::SendStatus::ok;
  }
  can::SendStatus clear_errors() noexcept override { return can::SendStatus::ok; }
  void poll(can::Duration) noexcept override {
    const can::MonoTime now = model_time(model_);
    for (int i = 0; i < 2; ++i) {
      can::WheelFeedback& w = feedback_.wheels[static_cast<std::size_t>(i)];
      w.position_mm = model_.encoder_mm(i);
      w.velocity_mm_s = model_.wheel_speed_mm_s(i);
      w.has_odometry = w.has_heartbeat = true;
      w.odometry_time = w.heartbeat_time = now;
      w.status = armed_ ? can::AxisStatus::enabled : can::AxisStatus::idle;
    }
  }
  const can::DrivesFeedback& feedback() const noexcept override { return feedback_; }
  int fd() const noexcept override { return -1; }
  bool is_host_frame(const can::CanFrame&) const noexcept override { return false; }

 private:
  RobotModel& model_;
  can::DrivesFeedback feedback_{};
  bool armed_ = false;
};

}  // namespace nav::sim
