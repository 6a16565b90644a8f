// nav::collision's moving discs (moving_discs.hpp): against a dense-sampling reference on
// seeded random cases (conservative: never free when the reference finds contact, never a
// contact later than the reference's), and named degenerate cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/collision/moving_discs.hpp"
#include "nav/collision/world.hpp"
#include "nav/geometry/expansion.hpp"

namespace {

using namespace nav::collision;
using nav::geometry::Pose;
using nav::geometry::Vec2;

constexpr double kPi = std::numbers::pi;
constexpr double kWheelBase = 250.0;

// A 300 × 200 mm robot with the fulcrum 100 mm from its back.
const std::vector<Vec2> kRobot = {{-100, -100}, {200, -100}, {200, 100}, {-100, 100}};

CollisionWorld robot_world(const std::vector<std::vector<Vec2>>& pieces = {}) {
  const double radius = nav::geometry::expansion_radius(kRobot);
  std::vector<nav::map::ExpandedPieceRef> refs;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    refs.push_back({static_cast<int>(i), 0, nav::geometry::expand(pieces[i], radius)});
  }
  return make_collision_world(kRobot, refs);
}

// The reference: does the robot polygon at `pose` touch the disc (closed sets)?
bool touches(const Pose& pose, Vec2 c, double r) {
  std::array<Vec2, 4> v;
  for (int i = 0; i < 4; ++i) v[i] = nav::geometry::to_world(pose, kRobot[i]);
  bool inside = true;
  for (int i = 0; i < 4; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % 4];
    if (cross(b - a, c - a) < 0) inside = false;
    const Vec2 ab = b - a;
    const double t = std::clamp(dot(c - a, ab) / norm2(ab), 0.0, 1.0);
    if (norm(a + ab * t - c) <= r) return true;
  }
  return inside;
}

// The first sampled time the robot touches any disc (negative: none within the horizon).
double reference_contact_s(const Motion& m, double max_progress, const MotionTiming& timing,
                           double horizon, const std::vector<MovingDisc>& discs, int samples) {
  for (int i = 0; i <= samples; ++i) {
    const double t = horizon * i / samples;
    const Pose p = pose_after(m, timing.progress_at(t, max_progress));
    for (const MovingDisc& d : discs) {
      const Vec2 c = d.center_mm + d.velocity_mm_s * std::min(t, d.moving_for_s);
      if (touches(p, c, d.radius_mm)) return t;
    }
  }
  return -1.0;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

TEST(MovingDiscs, ConservativeAgainstDenseSampling) {
  const int cases = std::getenv("NAV_LONG_TESTS") != nullptr ? 20000 : 4000;
  const CollisionWorld world = robot_world();
  const MovingDiscCheck check(world);
  std::mt19937_64 rng(1616);
  int contacts = 0, false_alarms = 0, frees = 0;
  double lost_sum = 0.0, lost_max = 0.0;
  for (int c = 0; c < cases; ++c) {
    const Pose start{0.0, 0.0, uniform(rng, -kPi, kPi)};
    const double vl = uniform(rng, -500, 500), vr = uniform(rng, -500, 500);
    const Motion m = motion_from_wheel_speeds(start, vl, vr, kWheelBase);
    MotionTiming timing;
    timing.speed = progress_per_s(vl, vr, kWheelBase);
    if (c % 3 == 1) timing.deceleration = timing.speed * uniform(rng, 0.5, 2.0);  // braking
    timing.horizon_s = c % 3 == 2 ? uniform(rng, 0.5, 2.0) : 1.5;
    const double max_progress = timing.speed * 1.5;
    std::vector<MovingDisc> discs(1 + c % 2);
    for (MovingDisc& d : discs) {
      const double a = uniform(rng, -kPi, kPi), dist = uniform(rng, 250, 1500);
      d.center_mm = {dist * std::cos(a), dist * std::sin(a)};
      d.radius_mm = uniform(rng, 80, 200);
      // Mostly towards the robot's neighbourhood, at up to 1.5 m/s.
      const Vec2 aim{uniform(rng, -400, 400), uniform(rng, -400, 400)};
      const Vec2 dir = aim - d.center_mm;
      d.velocity_mm_s = dir * (uniform(rng, 0, 1500) / norm(dir));
      if (c % 5 == 3) d.moving_for_s = uniform(rng, 0.0, 1.0);  // stands after that
    }
    MovingDiscOptions opt;
    opt.time_slices = 4 + c % 13;
    const CollisionResult r = check.free_distance(m, max_progress, timing, discs, opt);
    ASSERT_NE(r.status, CollisionStatus::invalid_motion) << c;
    const double t_ref =
        reference_contact_s(m, max_progress, timing, timing.horizon_s, discs, 2000);
    const bool blocked = r.status == CollisionStatus::contact;
    if (t_ref >= 0.0) {
      ++contacts;
      const double p_ref = timing.progress_at(t_ref, max_progress);
      ASSERT_TRUE(blocked) << "case " << c << ": free but the reference touches at t " << t_ref;
      ASSERT_LE(r.progress, p_ref + 1e-6) << "case " << c;
      lost_sum += p_ref - r.progress;
      lost_max = std::max(lost_max, p_ref - r.progress);
    } else if (blocked) {
      ++false_alarms;
    } else {
      ++frees;
    }
  }
  std::printf(
      "%d cases: %d contacts (progress given up: mean %.1f, max %.1f), %d free, "
      "%d false alarms\n",
      cases, contacts, contacts > 0 ? lost_sum / contacts : 0.0, lost_max, frees, false_alarms);
  EXPECT_GT(contacts, cases / 10);  // the cases are not vacuous
  EXPECT_GT(frees, cases / 10);
}

TEST(MovingDiscs, StandingDiscIsTodaysPolygonCheck) {
  const CollisionWorld world = robot_world({{{600, -400}, {800, -400}, {800, 400}, {600, 400}},
                                            {{-700, 300}, {-300, 300}, {-300, 500}, {-700, 500}}});
  const MovingDiscCheck check(world);
  std::mt19937_64 rng(77);
  int blocked_by_disc = 0;
  for (int c = 0; c < 2000; ++c) {
    const Pose start{uniform(rng, -100, 100), uniform(rng, -100, 100), uniform(rng, -kPi, kPi)};
    const double vl = uniform(rng, -500, 500), vr = uniform(rng, -500, 500);
    const Motion m = motion_from_wheel_speeds(start, vl, vr, kWheelBase);
    const MovingDisc disc{{uniform(rng, -800, 800), uniform(rng, -800, 800)}, 150.0, {0.0, 0.0}};
    if (std::hypot(disc.center_mm.x - start.x_mm, disc.center_mm.y - start.y_mm) < 450) continue;
    std::array<Vec2, 16> poly;
    disc_polygon(disc.center_mm, disc.radius_mm, 16, poly);
    const MovingObstacle today{poly};
    QueryOptions q;
    q.moving = {&today, 1};
    const double max_progress = 600.0;
    MotionTiming timing;
    timing.speed = std::max(1e-3, progress_per_s(vl, vr, kWheelBase));
    const CollisionResult a = free_distance_along(world, m, max_progress, q);
    const CollisionResult b =
        free_distance_with_discs(world, check, m, max_progress, timing, {&disc, 1});
    ASSERT_EQ(a.status, b.status) << c;
    ASSERT_NEAR(a.progress, b.progress, 1e-9) << c;
    ASSERT_EQ(a.contact.moving_obstacle, b.contact.moving_obstacle) << c;
    blocked_by_disc += a.contact.moving_obstacle == 0;
  }
  EXPECT_GT(blocked_by_disc, 50);  // not vacuous: the disc decides a part of them
}

// Straight ahead at 300 mm/s for 2 s (600 mm), the robot's front 200 mm ahead of the fulcrum.
struct Ahead {
  CollisionWorld world = robot_world();
  MovingDiscCheck check{world};
  Motion m = motion_from_wheel_speeds({0, 0, 0}, 300, 300, kWheelBase);
  MotionTiming timing{300.0, 0.0, 2.0};
};

TEST(MovingDiscs, DiscMovingAwayIsFreeWhereStandingStillIsNot) {
  Ahead s;
  MovingDisc d{{600.0, 0.0}, 150.0, {600.0, 0.0}};  // 250 mm ahead, twice as fast
  EXPECT_EQ(s.check.free_distance(s.m, 600.0, s.timing, {&d, 1}).status, CollisionStatus::free);
  d.velocity_mm_s = {0.0, 0.0};
  const CollisionResult still = s.check.free_distance(s.m, 600.0, s.timing, {&d, 1});
  EXPECT_EQ(still.status, CollisionStatus::contact);
  EXPECT_NEAR(still.progress, 600.0 - 200.0 - 150.0, 150.0 * (1 / std::cos(kPi / 16) - 1) + 1e-9);
}

TEST(MovingDiscs, HeadOnMeetsAtTheClosingSpeed) {
  Ahead s;
  const MovingDisc d{{1500.0, 0.0}, 150.0, {-500.0, 0.0}};
  // Gap 1500 − 200 − 150 = 1150 mm closing at 800 mm/s: t = 1.4375 s, progress 431.25 mm.
  for (int k : {8, 32, 64}) {
    MovingDiscOptions o;
    o.time_slices = k;
    const CollisionResult r = s.check.free_distance(s.m, 600.0, s.timing, {&d, 1}, o);
    ASSERT_EQ(r.status, CollisionStatus::contact);
    EXPECT_LE(r.progress, 431.25);
    // At most one slice of the disc's sweep (plus the 2 % polygon) early.
    EXPECT_GE(r.progress, 431.25 - 300.0 * (500.0 * 2.0 / k + 5.0) / 800.0 - 1e-6) << k;
    EXPECT_EQ(r.contact.moving_obstacle, 0);
  }
  // The same disc standing still (today's check) stops the robot 1.15 m ahead: no contact
  // within 600 mm, though the disc will be there.
  const MovingDisc still{{1500.0, 0.0}, 150.0, {0.0, 0.0}};
  EXPECT_EQ(s.check.free_distance(s.m, 600.0, s.timing, {&still, 1}).status, CollisionStatus::free);
}

TEST(MovingDiscs, CrossingAheadAndGoneIsFree) {
  Ahead s;
  // Crosses the robot's lane 700 mm ahead at 1.5 m/s, long gone when the robot gets there.
  const MovingDisc d{{700.0, -300.0}, 150.0, {0.0, 1500.0}};
  EXPECT_EQ(s.check.free_distance(s.m, 600.0, s.timing, {&d, 1}).status, CollisionStatus::free);
  // Crossing when the robot is there: contact.
  const MovingDisc late{{700.0, -2400.0}, 150.0, {0.0, 1500.0}};
  EXPECT_EQ(s.check.free_distance(s.m, 600.0, s.timing, {&late, 1}).status,
            CollisionStatus::contact);
}

TEST(MovingDiscs, StoppedRobotInTheWay) {
  const CollisionWorld world = robot_world();
  const MovingDiscCheck check(world);
  const Motion still = motion_from_wheel_speeds({0, 0, 0}, 0, 0, kWheelBase);
  MotionTiming timing{0.0, 0.0, 2.0};
  const MovingDisc coming{{1500.0, 0.0}, 150.0, {-800.0, 0.0}};
  const CollisionResult r = check.free_distance(still, 0.0, timing, {&coming, 1});
  EXPECT_EQ(r.status, CollisionStatus::contact);
  EXPECT_EQ(r.progress, 0.0);
  const MovingDisc passing{{1500.0, 800.0}, 150.0, {-800.0, 0.0}};
  EXPECT_EQ(check.free_distance(still, 0.0, timing, {&passing, 1}).status,
            CollisionStatus::stationary);
  // A braking robot that stops short: still hit where it stopped.
  const Motion ahead = motion_from_wheel_speeds({0, 0, 0}, 300, 300, kWheelBase);
  const MotionTiming braking{300.0, 600.0, 2.0};  // stops after 75 mm
  const CollisionResult b = check.free_distance(ahead, 600.0, braking, {&coming, 1});
  EXPECT_EQ(b.status, CollisionStatus::contact);
  EXPECT_NEAR(b.progress, 75.0, 1e-9);
}

// A disc that moves only for a while (MovingDisc::moving_for_s) stands where it got to: coming
// at a standing robot it stops short when its time runs out first, and reaches the robot when
// not. Stopping at once (0 s) is a standing disc.
TEST(MovingDiscs, DiscThatMovesOnlyForAWhileStandsAfter) {
  const CollisionWorld world = robot_world();
  const MovingDiscCheck check(world);
  const Motion still = motion_from_wheel_speeds({0, 0, 0}, 0, 0, kWheelBase);
  const MotionTiming timing{0.0, 0.0, 2.0};
  MovingDisc coming{{1500.0, 0.0}, 150.0, {-800.0, 0.0}};
  coming.moving_for_s = 0.5;  // stands at 1100
  EXPECT_EQ(check.free_distance(still, 0.0, timing, {&coming, 1}).status,
            CollisionStatus::stationary);
  EXPECT_EQ(coming.at(2.0), (Vec2{1100.0, 0.0}));
  coming.moving_for_s = 1.5;  // at 300: on the robot
  EXPECT_EQ(check.free_distance(still, 0.0, timing, {&coming, 1}).status, CollisionStatus::contact);
  // A robot driving at it meets it where it stands (the front at 1100 - 150 from the start).
  const Motion ahead = motion_from_wheel_speeds({0, 0, 0}, 500, 500, kWheelBase);
  coming.moving_for_s = 0.0;
  const MovingDisc standing{{1500.0, 0.0}, 150.0, {0.0, 0.0}};
  const MotionTiming driving{500.0, 0.0, 3.0};
  const CollisionResult a = check.free_distance(ahead, 1500.0, driving, {&coming, 1});
  const CollisionResult b = check.free_distance(ahead, 1500.0, driving, {&standing, 1});
  EXPECT_EQ(a.status, CollisionStatus::contact);
  EXPECT_NEAR(a.progress, b.progress, 1e-9);
  coming.moving_for_s = -1.0;
  EXPECT_EQ(check.free_distance(still, 0.0, timing, {&coming, 1}).status,
            CollisionStatus::invalid_motion);
}

TEST(MovingDiscs, CapsulePolygonContainsTheCapsule) {
  std::mt19937_64 rng(5);
  for (int c = 0; c < 500; ++c) {
    const Vec2 a{uniform(rng, -500, 500), uniform(rng, -500, 500)};
    const Vec2 b = c % 10 == 0 ? a : Vec2{uniform(rng, -500, 500), uniform(rng, -500, 500)};
    const double r = uniform(rng, 10, 300);
    std::array<Vec2, 32> out;
    const int n = capsule_polygon(a, b, r, 16, out);
    ASSERT_GE(n, 16);
    for (int i = 0; i < n; ++i) {  // convex, counter-clockwise
      ASSERT_GT(orient(out[i], out[(i + 1) % n], out[(i + 2) % n]), 0.0);
    }
    for (int k = 0; k < 50; ++k) {  // points of the capsule are inside
      const double s = uniform(rng, 0, 1), ang = uniform(rng, -kPi, kPi);
      const Vec2 p = a + (b - a) * s + Vec2{std::cos(ang), std::sin(ang)} * (r * 0.999);
      for (int i = 0; i < n; ++i) ASSERT_GE(orient(out[i], out[(i + 1) % n], p), 0.0);
    }
  }
  std::array<Vec2, 8> small;
  EXPECT_EQ(capsule_polygon({0, 0}, {1, 0}, 5, 16, small), 0);
}

TEST(MovingDiscs, InvalidInputs) {
  const CollisionWorld world = robot_world();
  const MovingDiscCheck check(world);
  const Motion m = motion_from_wheel_speeds({0, 0, 0}, 300, 300, kWheelBase);
  const MovingDisc d{{NAN, 0.0}, 150.0, {0.0, 0.0}};
  EXPECT_EQ(check.free_distance(m, 100.0, {300.0, 0.0, 1.0}, {&d, 1}).status,
            CollisionStatus::invalid_motion);
  const MovingDisc ok{{1000.0, 0.0}, 150.0, {0.0, 0.0}};
  EXPECT_EQ(check.free_distance(m, 100.0, {-1.0, 0.0, 1.0}, {&ok, 1}).status,
            CollisionStatus::invalid_motion);
  EXPECT_EQ(check.free_distance(m, 100.0, {0.0, 0.0, 0.0}, {&ok, 1}).status,
            CollisionStatus::invalid_motion);  // no horizon
  EXPECT_EQ(check.free_distance(m, 100.0, {300.0, 0.0, 0.0}, {}).status, CollisionStatus::free);
}

}  // namespace
