// The simulated robot (libs/sim): what it promises the run loop — wheels that follow setpoints
// late and no faster than their acceleration limit, encoders that count whole ticks, seeded
// slip, the exact arc for straight and turning motion — and its face on the drive layer.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "nav/geometry/kinematics.hpp"
#include "nav/sim/model_drives.hpp"
#include "nav/sim/robot_model.hpp"

namespace {

using namespace nav;

sim::RobotModelParams ideal() {
  sim::RobotModelParams p;
  p.wheel_base_mm = 280;
  p.max_wheel_speed_mm_s = 400;
  p.max_wheel_accel_mm_s2 = 1000;
  return p;
}

TEST(RobotModel, AcceleratesAtItsLimitThenDrivesStraight) {
  sim::RobotModel m(ideal(), {0, 0, 0});
  m.command(200, 200);
  m.advance(0.1);  // 0.1 s at 1000 mm/s^2: 100 mm/s, 5 mm
  EXPECT_NEAR(m.wheel_speed_mm_s(0), 100, 1e-6);
  EXPECT_NEAR(m.true_pose().x_mm, 5, 1e-6);
  m.advance(0.9);  // 200 mm/s from 0.2 s on: 20 mm ramp + 0.8 s x 200 = 180 mm
  EXPECT_NEAR(m.true_pose().x_mm, 180, 1e-6);
  EXPECT_NEAR(m.true_pose().y_mm, 0, 1e-9);
  EXPECT_NEAR(m.encoder_mm(0), 180, 1e-6);
}

TEST(RobotModel, TurnsOnTheSpotAndAlongArcsExactly) {
  sim::RobotModel m(ideal(), {0, 0, 0});
  m.command(-100, 100);
  m.advance(3.0);
  // Turning in place: the fulcrum stays, the heading follows the wheel travel / base.
  EXPECT_NEAR(m.true_pose().x_mm, 0, 1e-9);
  EXPECT_NEAR(m.true_pose().y_mm, 0, 1e-9);
  const double travel = m.encoder_mm(1);
  EXPECT_NEAR(m.true_pose().theta_rad, geometry::wrap_angle(2 * travel / 280), 1e-9);
  // An arc at constant wheel speeds (no acceleration limit to speak of): the closed-form circle,
  // radius W/2 (vr + vl)/(vr - vl) = 280 mm, angular rate (vr - vl)/W.
  sim::RobotModelParams fast = ideal();
  fast.max_wheel_accel_mm_s2 = 1e9;
  sim::RobotModel a(fast, {0, 0, 0});
  a.command(100, 300);
  a.advance(2.0);
  // The first physics step ramps both wheels from rest in their 1:3 ratio (the same circle) at
  // half speed on average: half a step of travel less.
  const double theta = 200.0 / 280.0 * (2.0 - 0.5 * fast.step_s);
  EXPECT_NEAR(a.true_pose().theta_rad, theta, 1e-6);
  EXPECT_NEAR(a.true_pose().x_mm, 280 * std::sin(theta), 1e-3);
  EXPECT_NEAR(a.true_pose().y_mm, 280 * (1 - std::cos(theta)), 1e-3);
}

TEST(RobotModel, LatencyDelaysTheSetpoint) {
  sim::RobotModelParams p = ideal();
  p.latency_s = 0.05;
  sim::RobotModel m(p, {0, 0, 0});
  m.command(200, 200);
  m.advance(0.049);
  EXPECT_EQ(m.wheel_speed_mm_s(0), 0);
  m.advance(0.011);
  EXPECT_GT(m.wheel_speed_mm_s(0), 0);
}

TEST(RobotModel, EncodersCountWholeTicks) {
  sim::RobotModelParams p = ideal();
  p.ticks_per_mm = 8;
  sim::RobotModel m(p, {0, 0, 0});
  m.command(123, 77);
  m.advance(0.737);
  for (int w = 0; w < 2; ++w) {
    const double ticks = m.encoder_mm(w) * 8;
    EXPECT_NEAR(ticks, std::round(ticks), 1e-9);
  }
}

TEST(RobotModel, SlipIsSeededAndMovesTheTruthNotTheEncoders) {
  sim::RobotModelParams p = ideal();
  p.slip_stddev = 0.02;
  p.seed = 7;
  sim::RobotModel a(p, {0, 0, 0}), b(p, {0, 0, 0});
  sim::RobotModel exact(ideal(), {0, 0, 0});
  for (sim::RobotModel* m : {&a, &b, &exact}) {
    m->command(300, 300);
    m->advance(2.0);
  }
  EXPECT_EQ(a.true_pose().x_mm, b.true_pose().x_mm);  // same seed, same run
  EXPECT_EQ(a.encoder_mm(0), exact.encoder_mm(0));    // the wheels turn as commanded
  EXPECT_NE(a.true_pose().x_mm, exact.true_pose().x_mm);
  EXPECT_NE(a.true_pose().y_mm, 0.0);  // uneven slip turns the robot
}

TEST(ModelDrives, IdleIgnoresSetpointsAndFeedbackCarriesTheModelClock) {
  sim::RobotModel m(ideal(), {0, 0, 0});
  sim::ModelDrives d(m);
  d.send_velocity(200, 200);  // not enabled: ignored
  m.advance(0.5);
  d.poll({});
  EXPECT_EQ(d.feedback().wheels[0].velocity_mm_s, 0);
  EXPECT_EQ(d.feedback().wheels[0].status, drive::AxisStatus::idle);
  EXPECT_EQ(d.enable(sim::model_time(m)), drive::EnableStatus::enabled);
  d.send_velocity(200, 200);
  m.advance(0.5);
  d.poll({});
  const drive::WheelFeedback& w = d.feedback().wheels[1];
  EXPECT_EQ(w.status, drive::AxisStatus::enabled);
  EXPECT_GT(w.velocity_mm_s, 0);
  EXPECT_EQ(w.odometry_time, sim::model_time(m));
  EXPECT_NEAR(drive::seconds(w.odometry_time.time_since_epoch()), 1.0, 1e-9);
  d.idle();
  m.advance(1.0);
  EXPECT_EQ(m.wheel_speed_mm_s(0), 0);
  // The run loop reads the truth through GroundTruth only.
  const sim::GroundTruth& truth = m;
  EXPECT_EQ(truth.true_pose().x_mm, m.true_pose().x_mm);
}

}  // namespace
