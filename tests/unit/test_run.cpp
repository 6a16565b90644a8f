// The run loop's parts (libs/run), each alone: latency compensation, opponents, the true
// clearance, the mission's shapes and NFs, the leg follower on an open table; and the loop
// itself: no allocation in any cycle of a simulated run with an opponent and re-planning.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <numbers>
#include <random>
#include <thread>

#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/docking.hpp"
#include "nav/geometry/kinematics.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/run/clearance.hpp"
#include "nav/run/latency.hpp"
#include "nav/run/leg_follower.hpp"
#include "nav/run/opponents.hpp"
#include "nav/run/runner.hpp"
#include "nav/run/sensor_feed.hpp"
#include "nav/run/shapes.hpp"
#include "nav/run/simulated.hpp"
#include "nav/sensing/udp.hpp"
#include "nav/sim/model_drives.hpp"
#include "nav/sim/robot_model.hpp"

#include "alloc_counter.hpp"
#include "planned_bundle.hpp"

namespace {

using namespace nav;
using geometry::Pose;
using geometry::Vec2;

const map::Bundle& eurobot() { return test::planned_eurobot(); }

dwa::RobotLimits limits_of(const map::Robot& r) {
  return {r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
}

TEST(CommandsInFlight, NoLatencyPredictsNothing) {
  const run::CommandsInFlight q(0.0, 0.05);
  EXPECT_EQ(q.count(), 0u);
  Pose p{100, 200, 0.3};
  dwa::WheelSpeeds v{100, 120};
  q.predict(p, v, {280, {400, 1000}, 0.05});
  EXPECT_EQ(p.x_mm, 100);
  EXPECT_EQ(v.left_mm_s, 100);
}

TEST(CommandsInFlight, DrivesTheQueuedCommandsAtTheAccelerationLimit) {
  // 60 ms at 20 ms cycles: three commands in flight, the oldest first.
  run::CommandsInFlight q(0.06, 0.02);
  ASSERT_EQ(q.count(), 3u);
  for (int i = 0; i < 3; ++i) q.push({200, 200});
  Pose p{0, 0, 0};
  dwa::WheelSpeeds v{200, 200};
  q.predict(p, v, {280, {400, 1000}, 0.02});
  EXPECT_NEAR(p.x_mm, 200 * 0.06, 1e-9);  // straight at constant speed: 12 mm
  EXPECT_NEAR(p.y_mm, 0, 1e-12);
  // From rest, the wheels ramp at 1000 mm/s^2: 20 mm/s per cycle, never the full 400.
  Pose q0{0, 0, 0};
  dwa::WheelSpeeds v0{0, 0};
  run::CommandsInFlight fast(0.06, 0.02);
  for (int i = 0; i < 3; ++i) fast.push({400, 400});
  fast.predict(q0, v0, {280, {400, 1000}, 0.02});
  EXPECT_NEAR(v0.left_mm_s, 60, 1e-9);
  EXPECT_NEAR(q0.x_mm, 0.5 * 1000 * 0.06 * 0.06, 1e-9);
}

// Without latency: a cycle starts from the last command where it is within one cycle's change
// of the reading, else as near it as that allows.
TEST(CommandsInFlight, WithoutLatencyStartsFromTheLastCommandNearTheReading) {
  run::CommandsInFlight q(0.0, 0.02);
  dwa::RobotLimits limits;
  limits.wheels.max_accel_mm_s2 = 1500;  // 30 mm/s a cycle
  limits.cycle_s = 0.02;
  EXPECT_EQ(q.lag_free({100, -50}, limits).left_mm_s, 70);  // nothing sent yet: 0, clamped
  q.push({380, -40});
  const dwa::WheelSpeeds s = q.lag_free({400, -50}, limits);
  EXPECT_EQ(s.left_mm_s, 380);  // braking, the report one cycle stale
  EXPECT_EQ(s.right_mm_s, -40);
  EXPECT_EQ(q.lag_free({200, -50}, limits).left_mm_s, 230);  // a wheel that does not follow
}

TEST(CommandsInFlight, PushKeepsTheNewestCommands) {
  run::CommandsInFlight q(0.04, 0.02);
  ASSERT_EQ(q.count(), 2u);
  q.push({1, 1});
  q.push({2, 2});
  q.push({3, 3});  // {1,1} has acted
  Pose p{0, 0, 0};
  dwa::WheelSpeeds v{2, 2};
  q.predict(p, v, {280, {400, 1e9}, 0.02});
  // {2,2} for a cycle, then {3,3}: the wheels reach 3 within the first of the four sub-steps.
  EXPECT_NEAR(p.x_mm, 2 * 0.02 + 2.5 * 0.005 + 3 * 0.015, 1e-12);
}

TEST(OpponentScript, ConstantSpeedTurnsRoundAtOnceWithoutAnAcceleration) {
  run::OpponentScript o;
  o.waypoints = {{0, 0}, {1000, 0}};
  o.speed_mm_s = 250;
  o.start_s = 1.0;
  o.loop = true;
  EXPECT_NEAR(o.position_at(0.5).x, 0.0, 1e-9);  // waits at the first waypoint
  EXPECT_NEAR(o.position_at(2.0).x, 250.0, 1e-9);
  EXPECT_NEAR(o.position_at(5.0).x, 1000.0, 1e-9);
  EXPECT_NEAR(o.position_at(5.2).x, 950.0, 1e-9);  // and straight back at full speed
  EXPECT_NEAR(o.position_at(9.0).x, 0.0, 1e-9);
}

TEST(OpponentScript, WithAnAccelerationItStartsAndStopsAtEachWaypoint) {
  run::OpponentScript o;
  o.waypoints = {{0, 0}, {1000, 0}};
  o.speed_mm_s = 300;
  o.accel_mm_s2 = 1500;
  o.loop = true;
  // Trapezoid: 0.2 s up to 300 mm/s (30 mm), 940 mm at 300 mm/s, 0.2 s down.
  const double leg_s = 1000.0 / 300.0 + 300.0 / 1500.0;
  EXPECT_NEAR(o.position_at(0.1).x, 0.5 * 1500 * 0.01, 1e-9);
  EXPECT_NEAR(o.position_at(0.2).x, 30.0, 1e-9);
  EXPECT_NEAR(o.position_at(1.2).x, 330.0, 1e-9);
  EXPECT_NEAR(o.position_at(leg_s - 0.1).x, 1000.0 - 7.5, 1e-9);
  EXPECT_NEAR(o.position_at(leg_s).x, 1000.0, 1e-9);
  EXPECT_NEAR(o.position_at(leg_s + 0.1).x, 1000.0 - 7.5, 1e-9);  // starts back from a stop
  EXPECT_NEAR(o.position_at(2.0 * leg_s).x, 0.0, 1e-9);
  // Its speed never jumps: successive 20 ms steps differ by at most a · dt² (plus rounding).
  double last_step = 0.0;
  for (double t = 0.02; t < 3.0 * leg_s; t += 0.02) {
    const double step = o.position_at(t).x - o.position_at(t - 0.02).x;
    EXPECT_LE(std::abs(step - last_step), 1500 * 0.02 * 0.02 + 1e-6) << t;
    last_step = step;
  }
  // A leg too short to reach the speed: a triangle, 2 sqrt(L / a) long.
  o.waypoints = {{0, 0}, {0, 60}};
  const double short_s = 2.0 * std::sqrt(60.0 / 1500.0);
  EXPECT_NEAR(o.position_at(0.5 * short_s).y, 30.0, 1e-9);
  EXPECT_NEAR(o.position_at(short_s).y, 60.0, 1e-9);
}

TEST(OpponentDiscs, HoldsUpToItsCapacityWithOutlinesAroundTheDisc) {
  run::OpponentDiscs d;
  for (std::size_t i = 0; i < run::OpponentDiscs::kCapacity; ++i) {
    EXPECT_TRUE(d.add({1000.0 + 500.0 * static_cast<double>(i), 1000}, 150, 40));
  }
  EXPECT_FALSE(d.add({0, 0}, 150, 0));
  ASSERT_EQ(d.size(), run::OpponentDiscs::kCapacity);
  ASSERT_EQ(d.for_controller().size(), d.size());
  ASSERT_EQ(d.for_planner().size(), d.size());
  // The true outline circumscribes the disc; the controller's is grown by 40 mm more.
  for (const Vec2 v : d.outline(0)) {
    EXPECT_GE(geometry::distance(v, {1000, 1000}), 150.0);
    EXPECT_LE(geometry::distance(v, {1000, 1000}), 150.0 / std::cos(std::numbers::pi / 16) + 1e-9);
  }
  for (const Vec2 v : d.for_controller()[0].polygon) {
    EXPECT_GE(geometry::distance(v, {1000, 1000}), 190.0);
  }
  EXPECT_EQ(d.for_planner()[1].radius_mm, 150);
  d.clear();
  EXPECT_TRUE(d.empty());
}

TEST(OpponentDiscs, ApproachWhileStoppingCountsBrakingCycleAndLatency) {
  // Robot at 400 mm/s braking at 1000 mm/s^2: 0.4 s, + 0.05 s cycle + 0.06 s latency.
  EXPECT_NEAR(run::approach_while_stopping_mm(300, 400, 1000, 0.05, 0.06), 300 * 0.51, 1e-9);
  EXPECT_NEAR(run::approach_while_stopping_mm(300, 0, 1000, 0.05, -1.0), 15, 1e-9);
}

TEST(TrueClearance, MeasuresToObstaclesAndOpponents) {
  const map::Bundle& b = eurobot();
  const collision::CollisionWorld exact = collision::make_collision_world(b, "default");
  run::OpponentDiscs none;
  // Heading +x, the robot's lowest point 25 mm above the bottom edge.
  double lowest = 0.0;
  for (const Vec2 v : exact.robot) lowest = std::min(lowest, v.y);
  const Pose near_wall{1200, -lowest + 25.0, 0.0};  // between the depot and the wall
  const double c = run::true_clearance_mm(exact, near_wall, none);
  EXPECT_GT(c, 0.0);
  EXPECT_LE(c, 25.0 + 1e-9);
  // An opponent on top of the robot: contact.
  run::OpponentDiscs on_top;
  on_top.add(near_wall.position(), 100, 0);
  EXPECT_EQ(run::true_clearance_mm(exact, near_wall, on_top), 0.0);
  // Measured to the disc itself, not to the 16-gon round it: 1 mm behind the robot's back edge,
  // where a vertex of the 16-gon points at the robot (it reaches 2 mm farther).
  double rearmost = 0.0;
  for (const Vec2 v : exact.robot) rearmost = std::min(rearmost, v.x);
  run::OpponentDiscs behind;
  behind.add({near_wall.x_mm + rearmost - 101.0, near_wall.y_mm}, 100, 0);
  EXPECT_NEAR(run::true_clearance_mm(exact, near_wall, behind), 1.0, 1e-6);
}

TEST(MissionGeometry, MarginWorldsAndCoordinateGoalNf) {
  const map::Bundle& b = eurobot();
  run::RunParams params;
  params.controller.ranking = dwa::Ranking::gdwa_rhc;
  run::Mission m;
  run::Leg named;
  named.goal_name = "target";
  named.goal = b.map.find_goal("target")->pose;
  run::Leg coordinates;
  coordinates.goal = {2000, 400, 0};
  m.legs = {named, coordinates};
  const run::MissionGeometry g(b, m, b.map.find_goal("start")->pose, params);
  const run::ShapeRuntime& s = g.shape("default");
  // The controller's outline is the exact one grown by the margin; the stalled one by half.
  EXPECT_NEAR(s.world.robot_radius_mm - s.exact.robot_radius_mm, params.safety_margin_mm * 1.4143,
              params.safety_margin_mm * 0.42);
  ASSERT_TRUE(s.stalled.has_value());
  EXPECT_LT(s.stalled->robot_radius_mm, s.world.robot_radius_mm);
  // The named goal's NF is the bundle's; the coordinate goal's is computed, with the seeds.
  EXPECT_EQ(g.leg_grid(0), b.find_nav_grid("target", "default"));
  ASSERT_NE(g.leg_grid(1), nullptr);
  EXPECT_LT(planning::nav_value(*g.leg_grid(1), {2000, 400}), 20.0);
  EXPECT_TRUE(std::isfinite(planning::nav_value(*g.leg_grid(1), {2600, 500})));
  run::Mission bad = m;
  bad.legs[0].shape = "no-such-shape";
  EXPECT_THROW(run::MissionGeometry(b, bad, {250, 250, 0}, params), Error);
  // The margin following σ: 15, 20, 25, 30 mm built beside the base 10 mm; a margin is rounded
  // up to the next step, NaN or below the base is the base, beyond the bound the bound.
  ASSERT_EQ(s.wider.size(), 4u);
  EXPECT_EQ(s.margin_at(NAN), 10.0);
  EXPECT_EQ(s.margin_at(3.0), 10.0);
  EXPECT_EQ(s.margin_at(10.0), 10.0);
  EXPECT_EQ(s.margin_at(10.5), 15.0);
  EXPECT_EQ(s.margin_at(20.0), 20.0);
  EXPECT_EQ(s.margin_at(29.0), 30.0);
  EXPECT_EQ(s.margin_at(500.0), 30.0);
  const geometry::Pose open_floor{1500, 1300, 0};
  EXPECT_EQ(&s.world_at(open_floor, false, 10.0), &s.world);
  EXPECT_EQ(&s.world_at(open_floor, false, 24.0), &s.wider[2]);
  EXPECT_GT(s.wider[3].robot_radius_mm, s.wider[0].robot_radius_mm);
  EXPECT_NE(s.disc_check, nullptr);
}

TEST(OpponentDiscs, MovingOnesSweepACapsuleForThePlanner) {
  run::OpponentDiscs d;
  ASSERT_TRUE(d.add_moving({1000, 1000}, 150, {400, 0}, 1.0));
  ASSERT_EQ(d.for_planner().size(), 1u);
  const planning::MovingObstacle& o = d.for_planner()[0];
  ASSERT_FALSE(o.polygon.empty());
  double right = -1e9, left = 1e9;
  for (const geometry::Vec2 v : o.polygon) {
    right = std::max(right, v.x);
    left = std::min(left, v.x);
  }
  EXPECT_NEAR(right, 1400 + 150, 10);  // where it will be in 1 s, and its radius
  EXPECT_NEAR(left, 1000 - 150, 10);
  EXPECT_EQ(d.center(0).x, 1000);
}

// The live sources stamp on the monotonic clock; the loop's filters run on run time.
TEST(SensorFeed, LiveMessagesMoveToRunTime) {
  sensing::UdpReceiver udp(0);
  sensing::UdpSender send(udp.port());
  sensing::Message m;
  m.kind = sensing::MessageKind::pose;
  m.pose = {1000.25, 500, 600, false, 0, 5, 0};
  ASSERT_TRUE(send.send(m));
  run::LiveSensorFeed feed(&udp, nullptr, 16);
  std::array<sensing::Message, 4> out{};
  std::size_t n = 0;
  for (int i = 0; i < 200 && n == 0; ++i) {
    n = feed.take(2.0, 1000.5, out);  // run time 2 s is monotonic 1000.5 s
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(n, 1u);
  EXPECT_NEAR(out[0].pose.t_s, 1.75, 1e-9);
  EXPECT_EQ(out[0].pose.x_mm, 500);
}

// The follower alone, on the ideal robot, one cycle at a time: reaches the goal and its heading.
TEST(LegFollower, ReachesGoalAndHeadingOnTheIdealRobot) {
  const map::Bundle& b = eurobot();
  const run::RunParams params;
  run::Mission m;
  run::Leg leg;
  leg.goal = {1200, 300, std::numbers::pi / 2};
  m.legs = {leg};
  const Pose start{400, 300, 0};
  run::MissionGeometry g(b, m, start, params);
  const dwa::RobotLimits limits = limits_of(b.map.robot);
  dwa::Controller controller(g.shape("default").world, limits, params.controller);
  run::LegFollower follower(controller, params, start.position());
  follower.start(m.legs[0], g.shape("default"), g.leg_grid(0), 0.0);
  sim::RobotModel model(run::simulated_robot_params(b, params), start);
  Pose pose = start;
  bool turned = false;
  run::LegEvent last = run::LegEvent::driving;
  for (int i = 0; i < 600 && last == run::LegEvent::driving; ++i) {
    const run::LegStep s = follower.step({model.time_s(),
                                          model.true_pose(),
                                          {model.wheel_speed_mm_s(0), model.wheel_speed_mm_s(1)}});
    turned = turned || std::string(s.status == nullptr ? "" : s.status) == "final-turn";
    last = s.event;
    model.command(s.command.left_mm_s, s.command.right_mm_s);
    model.advance(limits.cycle_s);
    pose = model.true_pose();
  }
  EXPECT_EQ(last, run::LegEvent::reached);
  EXPECT_TRUE(turned);
  EXPECT_LE(geometry::distance(pose.position(), leg.goal.position()), params.goal_tolerance_mm + 5);
  EXPECT_LE(std::abs(geometry::wrap_angle(pose.theta_rad - leg.goal.theta_rad)), 0.1);
}

TEST(LegFollower, ReportsNoPathAtOnceAndTimeOutAtTheLimit) {
  const map::Bundle& b = eurobot();
  run::RunParams params;
  params.time_limit_s = 1.0;
  run::Mission m;
  run::Leg inside;  // the centre of the totem: refused at set-up, naming it
  inside.goal = {1500, 900, 0};
  m.legs = {inside};
  const Pose start{400, 300, 0};
  try {
    run::MissionGeometry refused(b, m, start, params);
    ADD_FAILURE() << "a goal inside the totem was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps 'totem'"), std::string::npos) << e.what();
  }
  // Without a heading to dock at, the planner reports it: no path leads there.
  m.legs[0].final_heading = false;
  run::MissionGeometry g(b, m, start, params);
  dwa::Controller controller(g.shape("default").world, limits_of(b.map.robot), params.controller);
  {
    run::LegFollower f(controller, params, start.position());
    f.start(m.legs[0], g.shape("default"), nullptr, 0.0);
    const run::LegStep s = f.step({0.0, start, {0, 0}});
    if (s.event == run::LegEvent::no_path) {
      EXPECT_NE(std::string(s.message).find("no path"), std::string::npos) << s.message;
    }
  }
  run::Leg far;
  far.goal = {2700, 1700, 0};
  m.legs = {far};
  run::MissionGeometry g2(b, m, start, params);
  run::LegFollower f(controller, params, start.position());
  f.start(m.legs[0], g2.shape("default"), nullptr, 0.0);
  EXPECT_EQ(f.step({0.5, start, {0, 0}}).event, run::LegEvent::driving);
  const run::LegStep late = f.step({1.5, start, {0, 0}});
  EXPECT_EQ(late.event, run::LegEvent::timed_out);
  EXPECT_NE(std::string(late.message).find("within 1 s"), std::string::npos) << late.message;
}

// One leg on the Eurobot bundle, default parameters, the ideal simulated robot: the tests below
// drive it a cycle at a time with the tracked robots they choose.
struct LegRig {
  LegRig(Pose start_pose, Pose goal)
      : start(start_pose),
        mission(one_leg(goal)),
        geometry(eurobot(), mission, start, params),
        limits(limits_of(eurobot().map.robot)),
        controller(geometry.shape("default").world, limits, params.controller),
        follower(controller, params, start.position()),
        model(run::simulated_robot_params(eurobot(), params), start) {
    follower.start(mission.legs[0], geometry.shape("default"), nullptr, 0.0);
  }
  static run::Mission one_leg(Pose goal) {
    run::Mission m;
    m.legs.resize(1);
    m.legs[0].goal = goal;
    return m;
  }
  double robot_radius_mm() { return geometry.shape("default").exact.robot_radius_mm; }
  /// One cycle with these tracked robots; returns the follower's step.
  run::LegStep step(std::span<const collision::MovingDisc> discs,
                    std::span<const collision::MovingDisc> turned = {}) {
    run::LegInput in{
        model.time_s(), model.true_pose(), {model.wheel_speed_mm_s(0), model.wheel_speed_mm_s(1)}};
    in.discs = discs;
    in.turned = turned;
    const run::LegStep s = follower.step(in);
    model.command(s.command.left_mm_s, s.command.right_mm_s);
    model.advance(limits.cycle_s);
    return s;
  }

  const run::RunParams params;
  const Pose start;
  run::Mission mission;
  run::MissionGeometry geometry;
  dwa::RobotLimits limits;
  dwa::Controller controller;
  run::LegFollower follower;
  sim::RobotModel model;
};

// A goal counts as reached where the robot will stop, braking along the arc it is on: 5 mm
// short at 111 mm/s straight it stops 4 mm on and starts its final turn; at the same speed on
// a sharp arc (wheels -556 and 778 mm/s, both braking together) it goes 29 mm on, so it is
// not there yet and drives on (soak seed 3, run 687: 21 mm off with a 20 mm tolerance before).
TEST(LegFollower, ArrivesOnlyWhereItStopsBrakingAlongItsArc) {
  for (const bool arc : {false, true}) {
    SCOPED_TRACE(arc ? "on a sharp arc" : "straight");
    const Pose goal{2500, 450, std::numbers::pi / 2};
    const Pose at{2495, 450, 0};
    LegRig rig(at, goal);
    const dwa::WheelSpeeds measured =
        arc ? dwa::WheelSpeeds{-556, 778} : dwa::WheelSpeeds{111, 111};
    const run::LegStep s = rig.follower.step({0.0, at, measured});
    EXPECT_EQ(s.event, run::LegEvent::driving);
    EXPECT_EQ(std::string(s.status == nullptr ? "" : s.status) == "final-turn", !arc) << s.status;
  }
}

// A robot standing in the way of a tracked robot that never gives way, coming head-on at
// 350 mm/s along the line the robot stands on (its goal lies beyond it): the leg follower
// gets out of the predicted way (the escape manoeuvre) in time, and the circumcircles never
// touch. (Backing straight away along the opponent's way, as the stop points alone chose, it
// was caught against the table's edge.)
TEST(LegFollower, StandingRobotGetsOutOfTheWayOfAnOpponentThatNeverGivesWay) {
  LegRig rig({900, 500, 0}, {2000, 450, 0});
  const double robot_r = rig.robot_radius_mm();
  const Vec2 opponent_start{2100, 500}, opponent_v{-350, 0};
  constexpr double kOpponentR_mm = 150.0;
  double least_gap_mm = 1e9;
  bool evaded = false;
  for (int i = 0; i < 300; ++i) {  // 6 s: the opponent passes the robot's start by 900 mm
    const Vec2 opponent = opponent_start + opponent_v * rig.model.time_s();
    const std::array<collision::MovingDisc, 1> discs{
        collision::MovingDisc{opponent, kOpponentR_mm + rig.params.safety_margin_mm, opponent_v}};
    const run::LegStep s = rig.step(discs);
    evaded = evaded || std::string(s.status == nullptr ? "" : s.status) == "evading";
    least_gap_mm = std::min(least_gap_mm,
                            geometry::distance(rig.model.true_pose().position(),
                                               opponent_start + opponent_v * rig.model.time_s()) -
                                kOpponentR_mm - robot_r);
  }
  EXPECT_TRUE(evaded);
  EXPECT_GT(least_gap_mm, 0.0);
}

// A robot behind a tracked robot that drives away along the robot's way, then turns round at
// the end of its way and comes back, never giving way; the velocity the follower is given
// lags the true one by 0.4 s (the tracker's lag on a turn round). Given each moving robot
// also turned round (LegInput::turned), as nav-run hands them on, the robot keeps out of the
// way back as well and the two never touch; with the predicted way alone it followed close
// behind and was caught.
TEST(LegFollower, KeepsOutOfTheWayBackOfARobotThatTurnsRound) {
  double least_gap_mm[2] = {1e9, 1e9};  // predicted way only, with the way back
  for (const bool with_turned : {false, true}) {
    SCOPED_TRACE(with_turned ? "with the way back" : "predicted way only");
    LegRig rig({700, 500, 0}, {2500, 450, 0});
    const double robot_r = rig.robot_radius_mm();
    constexpr double kOpponentR_mm = 150.0, kTurnAt_s = 1.2, kLag_s = 0.4, kSpeed_mm_s = 300.0;
    const auto opponent_at = [&](double t) {
      const double x =
          t < kTurnAt_s ? 1250 + kSpeed_mm_s * t : 1250 + kSpeed_mm_s * (2 * kTurnAt_s - t);
      return Vec2{x, 500};
    };
    const auto velocity_at = [&](double t) {
      return Vec2{t < kTurnAt_s ? kSpeed_mm_s : -kSpeed_mm_s, 0};
    };
    for (int i = 0; i < 250; ++i) {  // 5 s
      const double t = rig.model.time_s();
      const Vec2 v = velocity_at(t - kLag_s);
      const double r = kOpponentR_mm + rig.params.safety_margin_mm;
      const std::array<collision::MovingDisc, 1> discs{collision::MovingDisc{opponent_at(t), r, v}};
      const std::array<collision::MovingDisc, 1> turned{
          collision::MovingDisc{opponent_at(t), r, Vec2{-v.x, -v.y}, 0.5}};
      rig.step(discs, with_turned ? std::span<const collision::MovingDisc>(turned)
                                  : std::span<const collision::MovingDisc>());
      const double gap_mm =
          geometry::distance(rig.model.true_pose().position(), opponent_at(rig.model.time_s())) -
          kOpponentR_mm - robot_r;
      least_gap_mm[with_turned] = std::min(least_gap_mm[with_turned], gap_mm);
    }
  }
  EXPECT_GT(least_gap_mm[1], 0.0);
  EXPECT_LT(least_gap_mm[0], least_gap_mm[1]);  // (-30 mm: the circumcircles overlapped)
}

// tests/scenarios/maps/edge-approach.yaml: a goal 8 mm from the table's right edge. Its docking
// approach is planned with the outline grown by 8, then 4 mm before the docking margin (2 mm),
// so it keeps what room the goal leaves: every pose along it stays clear with 4 mm. Planned
// with the docking margin alone, the arc into it ran along the edge closer than that, and the
// noisy robot, its estimate 3 mm off, touched the edge there (the docking soak, seed 1 run 133).
TEST(MissionGeometry, DockingApproachKeepsTheRoomTheGoalLeaves) {
  static const map::Bundle b =
      test::build_planned_bundle("tests/scenarios/maps/edge-approach.yaml");
  const run::RunParams params;
  run::Mission m;
  m.legs.resize(1);
  m.legs[0].goal = {2841, 1032, -97 * std::numbers::pi / 180};
  const Pose start{1596, 1248, 38 * std::numbers::pi / 180};
  const run::MissionGeometry geometry(b, m, start, params);
  const dwa::DockPlan& plan = geometry.leg_dock(0);
  ASSERT_TRUE(plan.needed());
  const collision::CollisionWorld roomy = collision::make_collision_world(b, "default", 4.0);
  const auto touching_steps = [&](const dwa::DockPlan& p) {
    int touching = 0;
    for (double s_mm = 0; s_mm <= p.approach_mm; s_mm += 1.0) {
      touching += collision::footprint_touches(roomy, dwa::approach_pose(p, s_mm)) ? 1 : 0;
    }
    return touching;
  };
  EXPECT_EQ(touching_steps(plan), 0);
  // The docking margin alone: an approach that comes closer.
  const run::ShapeRuntime& shape = geometry.shape("default");
  const dwa::DockPlan tight =
      dwa::plan_dock(shape.world, shape.dock, m.legs[0].goal, start.position(), true);
  ASSERT_TRUE(tight.needed());
  EXPECT_GT(touching_steps(tight), 0);
}

// tests/scenarios/maps/pocket.yaml: two obstacles beside the table's left edge closer together
// than the circumcircle, which the rectangular robot can still drive between. A robot that got
// into the pocket (an evasion carried it there in the docking soak) used to end its leg no-path
// at once; it now backs out the way it came to where the tangent graph finds a path, and goes on.
// One that started the leg there has no way it came: no path, at once, as before.
TEST(LegFollower, BacksOutOfAPocketTheTangentGraphHasNoWayOutOf) {
  static const map::Bundle b = test::build_planned_bundle("tests/scenarios/maps/pocket.yaml");
  const run::RunParams params;
  run::Mission m;
  m.legs.resize(1);
  m.legs[0].goal = b.map.find_goal("beyond")->pose;
  const Pose outside = b.map.find_goal("outside")->pose, inside = b.map.find_goal("inside")->pose;
  const dwa::RobotLimits limits = limits_of(b.map.robot);
  for (const bool came_from_outside : {false, true}) {
    run::MissionGeometry geometry(b, m, inside, params);
    run::ShapeRuntime& shape = geometry.shape("default");
    ASSERT_FALSE(shape.planner->plan(inside.position(), m.legs[0].goal.position()));
    ASSERT_TRUE(shape.planner->plan(outside.position(), m.legs[0].goal.position()));
    dwa::Controller controller(shape.world, limits, params.controller);
    run::LegFollower follower(controller, params, inside.position());
    follower.start(m.legs[0], shape, nullptr, 0.0);
    double t = 0.0;
    if (came_from_outside) {  // a cycle there (a path), then in the pocket
      ASSERT_EQ(follower.step(run::LegInput{t, outside, {0.0, 0.0}}).event, run::LegEvent::driving);
      t += params.replan_period_s;
    }
    sim::RobotModel model(run::simulated_robot_params(b, params), inside);
    run::LegEvent last = run::LegEvent::driving;
    bool backed_out = false;
    for (int i = 0; i < 1000 && last == run::LegEvent::driving; ++i) {  // 20 s
      const run::LegStep s =
          follower.step(run::LegInput{t + model.time_s(),
                                      model.true_pose(),
                                      {model.wheel_speed_mm_s(0), model.wheel_speed_mm_s(1)}});
      last = s.event;
      backed_out |= s.status != nullptr && std::string(s.status) == "backing-out";
      model.command(s.command.left_mm_s, s.command.right_mm_s);
      model.advance(limits.cycle_s);
      ASSERT_FALSE(collision::footprint_touches(shape.exact, model.true_pose()));
    }
    EXPECT_EQ(last, came_from_outside ? run::LegEvent::reached : run::LegEvent::no_path);
    EXPECT_EQ(backed_out, came_from_outside);
  }
}

// A standing tracked robot whose disc the robot's circumcircle already overlaps (an opponent
// that waits for the robot to leave): the circle test refuses every motion, moving away too,
// so the follower hands such a disc to the exact check as a polygon, and the robot leaves.
TEST(LegFollower, LeavesAStandingRobotItsCircumcircleOverlaps) {
  LegRig rig({900, 500, 0}, {500, 500, 0});
  // The robot's front is 140 mm ahead of its fulcrum: a 160 mm disc 330 mm ahead leaves its
  // outline 30 mm clear, the circles overlap by about 30 mm.
  const std::array<collision::MovingDisc, 1> discs{
      collision::MovingDisc{{1230, 500}, 160.0, {0.0, 0.0}}};
  ASSERT_LT(330.0, rig.robot_radius_mm() + 160.0);
  for (int i = 0; i < 200; ++i) rig.step(discs);  // 4 s
  EXPECT_GT(geometry::distance(rig.model.true_pose().position(), rig.start.position()), 50.0);
}

// A robot whose outline, grown by the safety margin, overlaps the table's edge (7 mm clear of
// it, the margin 10 mm) and that stalls there plans with half the margin (ShapeRuntime::
// stalled). When the stall watch's hold ends it keeps that margin until it is clear of the full
// one: back in the full margin while overlapping it, only motions that do not deepen the
// overlap were admissible, and one such turn touched in the soak with the heading 1° off.
TEST(LegFollower, KeepsTheStalledMarginUntilClearOfTheFullOne) {
  LegRig rig({1200, 147, 0}, {2600, 500, std::numbers::pi});  // to the bundle's target
  run::ShapeRuntime& shape = rig.geometry.shape("default");
  ASSERT_TRUE(shape.stalled.has_value());
  // Along the edge: standing for the first 2 s (the watch finds the stall), then 20 mm/s (the
  // next watch, 2 s later, finds it moving: the hold ends 3 s after the stall was found).
  const auto pose_at = [](double t) { return Pose{1200 + 20 * std::max(0.0, t - 2.0), 147, 0}; };
  bool stalled_seen = false;
  for (int i = 0; i <= 300; ++i) {  // 6 s
    const double t = 0.02 * i;
    const Pose p = pose_at(t);
    ASSERT_TRUE(collision::footprint_touches(shape.world, p));
    ASSERT_FALSE(collision::footprint_touches(*shape.stalled, p));
    const run::LegStep s = rig.follower.step({t, p, {0, 0}});
    ASSERT_EQ(s.event, run::LegEvent::driving) << s.message;
    const bool stalled_world = &rig.controller.world() == &*shape.stalled;
    stalled_seen = stalled_seen || stalled_world;
    if (t > 5.5) {
      EXPECT_TRUE(stalled_world) << "t " << t;
    }
  }
  EXPECT_TRUE(stalled_seen);
}

TEST(Controller, SpeedCapLimitsTheWindowAndABrakingRobotBrakesAtTheLimit) {
  const map::Bundle& b = eurobot();
  const run::RunParams params;
  run::Mission m;
  m.legs = {run::Leg{}};
  m.legs[0].goal = {2000, 450, 0};  // at y 500 its front corner would touch crate_b
  run::MissionGeometry g(b, m, {900, 500, 0}, params);
  const dwa::RobotLimits limits = limits_of(b.map.robot);
  dwa::Controller controller(g.shape("default").world, limits, params.controller);
  dwa::CycleInput c;
  c.pose = {900, 500, 0};
  c.target = {2000, 500};
  c.measured = {300, 300};
  c.speed_cap_mm_s = 320;
  dwa::CycleResult r = controller.cycle(c);
  for (const dwa::Sample& x : controller.samples()) {
    EXPECT_LE(std::max(std::abs(x.speeds.left_mm_s), std::abs(x.speeds.right_mm_s)), 320.0 + 1e-9);
  }
  EXPECT_LE(std::max(r.command.left_mm_s, r.command.right_mm_s), 320.0 + 1e-9);
  // Far above the cap: slowing down by between half and one cycle's change at the acceleration
  // limit, nothing the drives cannot reach in a cycle (no stop sample).
  c.measured = {700, 700};
  c.speed_cap_mm_s = 150;
  r = controller.cycle(c);
  const double dv = limits.wheels.max_accel_mm_s2 * limits.cycle_s;
  ASSERT_FALSE(controller.samples().empty());
  for (const dwa::Sample& x : controller.samples()) {
    EXPECT_GE(std::min(x.speeds.left_mm_s, x.speeds.right_mm_s), 700.0 - dv - 1e-9);
    EXPECT_LE(std::max(x.speeds.left_mm_s, x.speeds.right_mm_s), 700.0 - 0.5 * dv + 1e-9);
  }
}

// Simulated time that records how many allocations each cycle made (between the loop's now()
// at its start and next_cycle() at its end).
class CountingClock final : public run::CycleClock {
 public:
  explicit CountingClock(sim::RobotModel& model) : model_(model) {}
  drive::MonoTime now() override {
    start_ = g_allocations.load();
    return sim::model_time(model_);
  }
  void next_cycle(double cycle_s) override {
    per_cycle.push_back(g_allocations.load() - start_);
    start_ = g_allocations.load();  // the push itself is the test's, not the loop's
    model_.advance(cycle_s);
  }
  std::vector<long> per_cycle;

 private:
  sim::RobotModel& model_;
  long start_ = 0;
};

// Also with the match's sensors: the pose filter, two tracked robots as moving discs, the
// margin following σ.
TEST(RunMission, NoCycleAllocatesWithAnOpponentReplanningAndDocking) {
  const map::Bundle& b = eurobot();
  g_counting = true;  // every cycle of the runs below is counted
  const long before = g_allocations.load();
  ::operator delete(::operator new(16));  // the counter itself works (not elidable)
  ASSERT_EQ(g_allocations.load(), before + 1);
  run::RunParams params;
  params.sim_latency_s = 0.04;
  params.latency_compensation_s = 0.04;
  params.sim_ticks_per_mm = 20;
  params.sim_slip_stddev = 0.005;
  params.replan_period_s = 0.25;
  run::OpponentScript opponent;  // crosses the robot's way, back and forth, giving way
  opponent.waypoints = {{1200, 1300}, {1200, 300}};
  opponent.speed_mm_s = 250;
  opponent.loop = true;
  opponent.give_way_mm = 400;
  run::OpponentScript second;  // and one that never gives way, far from the robot's way
  second.waypoints = {{2200, 1700}, {2700, 1700}};
  second.speed_mm_s = 300;
  second.loop = true;
  const run::OpponentScript both[] = {opponent, second};
  for (const bool sensing : {false, true})
    for (const dwa::Ranking ranking : {dwa::Ranking::dwa, dwa::Ranking::gdwa_rhc}) {
      SCOPED_TRACE(sensing ? "sensing" : "no sensing");
      params.controller.ranking = ranking;
      params.sim_sensors.localisation_enabled = sensing;
      params.sim_sensors.detector_enabled = sensing;
      run::RunSetup setup;
      setup.bundle = &b;
      run::Leg leg;
      leg.goal = {2500, 400, 0};  // a coordinate goal: its NF computed at set-up
      run::Leg docked;            // below crate_a, facing it: docked (docs/docking.md)
      docked.goal = {930, 445, 109 * std::numbers::pi / 180};
      run::Leg back;
      back.goal_name = "start";
      back.goal = b.map.find_goal("start")->pose;
      setup.mission.legs = {leg, docked, back};
      setup.start = b.map.find_goal("start")->pose;
      setup.params = params;
      setup.opponents = sensing ? std::span<const run::OpponentScript>(both)
                                : std::span<const run::OpponentScript>(&opponent, 1);
      sim::RobotModel model(run::simulated_robot_params(b, params), setup.start);
      run::SimSensorFeed feed(params.sim_sensors, model, params.seed);
      if (sensing) {
        setup.sensors = &feed;
        setup.opponents_from_sensors = true;
        setup.margin_follows_sigma = true;
      }
      sim::ModelDrives drives(model);
      CountingClock clock(model);
      clock.per_cycle.reserve(100000);
      std::ofstream log("/dev/null");
      setup.drives = &drives;
      setup.clock = &clock;
      setup.truth = &model;
      setup.log = &log;
      setup.supervisor.odometry_stale_s = 3 * b.map.robot.cycle_s;
      setup.supervisor.heartbeat_stale_s = 10 * b.map.robot.cycle_s;
      const run::RunReport r = run::run_mission(setup);
      ASSERT_GT(clock.per_cycle.size(), 100u) << r.message;
      EXPECT_GE(r.legs_reached, 2) << r.message;  // the docked goal too
      // The cycle that ends the run writes its one-line message; no other cycle allocates.
      int allocating = 0;
      for (std::size_t i = 0; i < clock.per_cycle.size(); ++i) {
        if (clock.per_cycle[i] != 0) {
          ++allocating;
          EXPECT_LE(clock.per_cycle[i], 1) << "cycle " << i;
        }
      }
      EXPECT_LE(allocating, 1) << dwa::to_string(ranking) << ": " << r.message;
      if (sensing) {
        EXPECT_GE(r.tracks_started, 2u);
        EXPECT_GT(r.localisation.accepted, 10u);
      }
    }
  g_counting = false;
}

// Drives whose latency the controller was not told (controller.latency_s left at 0, the
// drives 40 ms late): the speeds the drives report trail the setpoints by two cycles. Starting
// each cycle's window from those readings braked at about half the limit, and the robot hit
// the obstacles beside both goals; starting from the last setpoints within a cycle's change of
// the readings it brakes in time (CommandsInFlight::lag_free).
TEST(RunMission, DrivesLateByAnUnknownLatencyStillBrakeInTime) {
  const map::Bundle& b = eurobot();
  run::RunParams params;
  params.sim_latency_s = 0.04;
  params.sim_ticks_per_mm = 20;
  params.sim_slip_stddev = 0.005;
  for (const Pose goal :
       {Pose{2600, 500, std::numbers::pi}, Pose{2500, 1500, std::numbers::pi / 2}}) {
    SCOPED_TRACE(goal.x_mm);
    run::RunSetup setup;
    setup.bundle = &b;
    run::Leg leg;
    leg.goal = goal;
    setup.mission.legs = {leg};
    setup.start = b.map.find_goal("start")->pose;
    setup.params = params;
    std::ofstream log("/dev/null");
    setup.log = &log;
    const run::RunReport r = run::run_simulated(setup);
    EXPECT_EQ(r.outcome, run::RunOutcome::reached) << r.message;
    EXPECT_GT(r.min_clearance_mm, 0.0) << r.message;
  }
}

}  // namespace

// Docking (docs/docking.md) on the Eurobot bundle: goals only the exact outline at their heading
// fits. The plan's approach is checked against a dense reference: the outline grown by the
// docking margin at every millimetre of it, and at every half degree of a turn at the pre-dock
// pose.
namespace docking {
struct Worlds {
  collision::CollisionWorld controller, dock;
};
const Worlds& worlds() {
  static const Worlds w{
      collision::make_collision_world(eurobot(), "default", run::RunParams{}.safety_margin_mm),
      collision::make_collision_world(eurobot(), "default", run::RunParams{}.dock_margin_mm)};
  return w;
}
std::span<const map::ObstacleGeometry> names() { return eurobot().obstacles; }
// A seeded random goal pose on the table that the outline fits at (grown by the docking margin)
// but cannot turn at with the safety margin.
Pose random_goal_needing_docking(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(0, 3000), y(0, 2000),
      th(-std::numbers::pi, std::numbers::pi);
  for (;;) {
    const Pose g{x(rng), y(rng), th(rng)};
    if (!collision::footprint_touches(worlds().dock, g) &&
        !dwa::turns_freely(worlds().controller, g.position())) {
      return g;
    }
  }
}
// The reference: every pose of the approach, every heading at the pre-dock pose.
void expect_approach_free(const dwa::DockPlan& plan, const Pose& goal) {
  const collision::CollisionWorld& w = worlds().dock;
  for (double s = 0.0; s <= plan.approach_mm; s += 1.0) {
    const Pose p = dwa::approach_pose(plan, s);
    ASSERT_FALSE(collision::footprint_touches(w, p)) << "approach touches " << s << " mm out";
  }
  // The turn on the spot at the goal from the entry heading to the goal's, where they differ.
  const double turn = geometry::wrap_angle(goal.theta_rad - plan.entry.theta_rad);
  EXPECT_NEAR(geometry::distance(plan.entry.position(), goal.position()), 0.0, 1e-9);
  for (int k = 0; k <= 360; ++k) {
    const Pose at{goal.x_mm, goal.y_mm, plan.entry.theta_rad + turn * k / 360.0};
    ASSERT_FALSE(collision::footprint_touches(w, at)) << "turn at the goal touches";
  }
  const Pose pre = plan.predock;
  if (plan.via) {
    // The turn on the spot at the junction, from the outer stretch's heading to the inner one's,
    // then the outer stretch out to the pre-dock pose.
    const Pose j = dwa::approach_pose(plan, plan.approach_mm);
    ASSERT_NEAR(geometry::distance(j.position(), plan.outer.entry.position()), 0.0, 1e-6);
    const double jturn = geometry::wrap_angle(j.theta_rad - plan.outer.entry.theta_rad);
    for (int k = 0; k <= 360; ++k) {
      const Pose at{j.x_mm, j.y_mm, plan.outer.entry.theta_rad + jturn * k / 360.0};
      ASSERT_FALSE(collision::footprint_touches(w, at)) << "turn at the junction touches";
    }
    for (double s = 0.0; s <= plan.outer.length_mm; s += 1.0) {
      ASSERT_FALSE(collision::footprint_touches(w, dwa::approach_pose(plan.outer, s)))
          << "outer stretch touches " << s << " mm out";
    }
  }
  EXPECT_NEAR(
      geometry::distance(dwa::approach_pose(plan.first(), plan.first().length_mm).position(),
                         pre.position()),
      0.0, 1e-6);
  for (int k = 0; k < 720; ++k) {
    ASSERT_FALSE(collision::footprint_touches(w, {pre.x_mm, pre.y_mm, k * std::numbers::pi / 360}))
        << "pre-dock turn touches at " << k * 0.5 << " deg";
  }
}
}  // namespace docking

TEST(Docking, PlansAStraightOrCurvedApproachWhereTurningOnTheSpotIsBlocked) {
  const auto& w = docking::worlds();
  const std::span<const map::ObstacleGeometry> names = docking::names();
  const double deg = std::numbers::pi / 180.0;
  // In front of the totem, 35 mm from it: straight in from the north.
  const Pose totem{1500, 1200, -90 * deg};
  const dwa::DockPlan a = dwa::plan_dock(w.controller, w.dock, totem, {300, 1000}, true, names);
  ASSERT_TRUE(a.needed()) << a.reason;
  EXPECT_FALSE(dwa::turns_freely(w.controller, totem.position()));
  docking::expect_approach_free(a, totem);
  // Along the bottom edge between a depot and the border: no straight line, an arc.
  const Pose edge{2563, 172, 1 * deg};
  const dwa::DockPlan b = dwa::plan_dock(w.controller, w.dock, edge, {300, 1000}, true, names);
  ASSERT_TRUE(b.needed()) << b.reason;
  EXPECT_NE(b.curvature_per_mm, 0.0);
  docking::expect_approach_free(b, edge);
  // In the open: none needed.
  EXPECT_EQ(dwa::plan_dock(w.controller, w.dock, {700, 1250, 0}, {300, 1000}, true, names).kind,
            dwa::DockPlan::Kind::none);
  // Inside the totem: impossible, naming it.
  const dwa::DockPlan c = dwa::plan_dock(w.controller, w.dock, {1500, 900, 0}, {0, 0}, true, names);
  EXPECT_EQ(c.kind, dwa::DockPlan::Kind::impossible);
  EXPECT_NE(c.reason.find("'totem'"), std::string::npos) << c.reason;
}

// Where no single stretch leads in (forward 88 mm free, then the totem; in reverse 26 mm, then
// crate_b; nowhere to turn on either), a junction on the way in: the approach from the pre-dock
// pose to it, a turn on the spot there, the short stretch into the goal (docking soak, seed 2).
TEST(Docking, TurnsOnTheWayInWhereNoSingleStretchLeadsIn) {
  const auto& w = docking::worlds();
  const double deg = std::numbers::pi / 180.0;
  const Pose goal{1845, 826, 16 * deg};
  const dwa::DockPlan p =
      dwa::plan_dock(w.controller, w.dock, goal, {2142, 1319}, true, docking::names());
  ASSERT_TRUE(p.needed()) << p.reason;
  EXPECT_TRUE(p.via);
  EXPECT_GT(std::abs(geometry::wrap_angle(p.outer.entry.theta_rad - goal.theta_rad)), 10 * deg);
  EXPECT_LE(p.approach_mm, dwa::kMaxJunction_mm);
  docking::expect_approach_free(p, goal);
  EXPECT_TRUE(dwa::turns_freely(w.controller, p.predock.position()));
}

// Seeded random goal poses the outline fits at (grown by the docking margin) but cannot turn at:
// every plan found passes the dense reference; the share found is reported.
TEST(Docking, RandomPlansPassTheDenseReference) {
  const auto& w = docking::worlds();
  const std::span<const map::ObstacleGeometry> names = docking::names();
  std::mt19937_64 rng(17);
  int tried = 0, planned = 0, via = 0;
  while (tried < 150) {
    const Pose g = docking::random_goal_needing_docking(rng);
    ++tried;
    const dwa::DockPlan p = dwa::plan_dock(w.controller, w.dock, g, {1500, 1000}, true, names);
    if (p.kind == dwa::DockPlan::Kind::impossible) {
      EXPECT_FALSE(p.reason.empty());
      continue;
    }
    ASSERT_TRUE(p.needed());
    ++planned;
    via += p.via;
    docking::expect_approach_free(p, g);
  }
  std::printf("docking plans: %d of %d random poses that need one (%d with a turn on the way in)\n",
              planned, tried, via);
  EXPECT_GT(planned, tried / 2);
}

// The same for plans with a turn on the way in (rare among random poses: one in a hundred or so
// of those that need docking): seeded poses until 12 such plans, each against the reference.
TEST(Docking, RandomTwoStretchPlansPassTheDenseReference) {
  const auto& w = docking::worlds();
  const std::span<const map::ObstacleGeometry> names = docking::names();
  std::mt19937_64 rng(23);
  int tried = 0, via = 0, impossible = 0;
  while (via < 12 && tried < 5000) {
    const Pose g = docking::random_goal_needing_docking(rng);
    ++tried;
    const dwa::DockPlan p = dwa::plan_dock(w.controller, w.dock, g, {1500, 1000}, true, names);
    impossible += p.kind == dwa::DockPlan::Kind::impossible;
    if (!p.via) continue;
    ++via;
    docking::expect_approach_free(p, g);
  }
  std::printf(
      "%d plans with a turn on the way in among %d poses that need docking (%d impossible)\n", via,
      tried, impossible);
  EXPECT_EQ(via, 12);
}

// The approach controller on the ideal kinematics, from the pre-dock pose (and 8 mm, 2° off it
// where the approach is 100 mm or longer): it stops on the goal within 2.5 mm and 1°, forward
// and in reverse, without touching.
TEST(Docking, TheApproachEndsOnTheGoal) {
  const auto& w = docking::worlds();
  const std::span<const map::ObstacleGeometry> names = docking::names();
  const double deg = std::numbers::pi / 180.0;
  const dwa::RobotLimits limits = limits_of(eurobot().map.robot);
  dwa::DockLimits dl;
  dl.wheel_base_mm = limits.wheel_base_mm;
  dl.max_wheel_accel_mm_s2 = limits.wheels.max_accel_mm_s2;
  dl.cycle_s = limits.cycle_s;
  dl.accel_mm_s2 = 0.5 * dl.max_wheel_accel_mm_s2;
  for (const Pose goal :
       {Pose{1500, 1200, -90 * deg}, Pose{2563, 172, 1 * deg}, Pose{930, 445, 109 * deg}}) {
    for (const bool allow_reverse : {true, false}) {
      const dwa::DockPlan plan =
          dwa::plan_dock(w.controller, w.dock, goal, {300, 1000}, allow_reverse, names);
      if (!plan.needed()) continue;
      for (const Pose off : {Pose{0, 0, 0}, Pose{8, -8, 2 * deg}}) {
        // An offset is corrected on the way in: only an approach of some length can.
        if (off.x_mm != 0.0 && plan.approach_mm < 100.0) continue;
        Pose p{plan.predock.x_mm + off.x_mm, plan.predock.y_mm + off.y_mm,
               plan.predock.theta_rad + off.theta_rad};
        dwa::WheelSpeeds v{0, 0};
        for (int i = 0; i < 1500; ++i) {
          const dwa::DockStep s = dwa::dock_command(w.dock, plan, p, v, dl);
          p = geometry::advance_wheels(p, 0.5 * (v.left_mm_s + s.command.left_mm_s) * dl.cycle_s,
                                       0.5 * (v.right_mm_s + s.command.right_mm_s) * dl.cycle_s,
                                       dl.wheel_base_mm);
          v = s.command;
          ASSERT_FALSE(collision::footprint_touches(w.dock, p)) << i;
        }
        EXPECT_LT(geometry::distance(p.position(), goal.position()), 2.5)
            << goal.x_mm << "," << goal.y_mm << (plan.reverse() ? " reverse" : " forward");
        EXPECT_LT(std::abs(geometry::wrap_angle(p.theta_rad - plan.entry.theta_rad)), 1.0 * deg);
      }
    }
  }
}
