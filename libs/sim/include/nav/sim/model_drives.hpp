#pragma once
// The simulated robot behind the drive layer's seam (nav::drive::WheelDrives), in-process:
// setpoints go to the robot model, encoder travel and wheel speeds come back stamped with the
// model's clock. `nav-run --bus sim`, the scenario suite and the soak drive it; nav-sim puts
// the same model behind a real protocol on a bus instead (nav::can's drive side).

#include "nav/drive/wheel_drives.hpp"
#include "nav/sim/robot_model.hpp"

namespace nav::sim {

/// The model's time on the monotonic-clock type the drive layer uses.
inline drive::MonoTime model_time(const RobotModel& model) {
  return drive::MonoTime{} + drive::from_seconds(model.time_s());
}

class ModelDrives final : public drive::WheelDrives {
 public:
  explicit ModelDrives(RobotModel& model) : model_(model) {}

  drive::SendStatus send_velocity(double left_mm_s, double right_mm_s) noexcept override {
    if (!armed_) return drive::SendStatus::ok;  // an idle axis ignores setpoints
    model_.command(left_mm_s, right_mm_s);
    return drive::SendStatus::ok;
  }
  drive::EnableStatus enable(drive::MonoTime) noexcept override {
    armed_ = true;
    return drive::EnableStatus::enabled;
  }
  drive::SendStatus idle() noexcept override {
    model_.command(0.0, 0.0);
    armed_ = false;
    return drive::SendStatus::ok;
  }
  drive::SendStatus clear_errors() noexcept override { return drive::SendStatus::ok; }
  void poll(drive::Duration) noexcept override {
    const drive::MonoTime now = model_time(model_);
    for (int i = 0; i < 2; ++i) {
      drive::WheelFeedback& w = feedback_.wheels[static_cast<std::size_t>(i)];
      w.position_mm = model_.encoder_mm(i);
      w.velocity_mm_s = model_.wheel_speed_mm_s(i);
      w.has_odometry = w.has_heartbeat = true;
      w.odometry_time = w.heartbeat_time = now;
      w.status = armed_ ? drive::AxisStatus::enabled : drive::AxisStatus::idle;
    }
  }
  const drive::DrivesFeedback& feedback() const noexcept override { return feedback_; }

 private:
  RobotModel& model_;
  drive::DrivesFeedback feedback_{};
  bool armed_ = false;
};

}  // namespace nav::sim
