// nav::estimate::Tracker: association, constant-velocity estimation, the stale policy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "nav/estimate/tracker.hpp"

namespace {

using nav::estimate::Detection;
using nav::estimate::Tracker;
using nav::estimate::TrackerParams;
using nav::estimate::TrackOutput;

Detection at(double x, double y, int id = -1, double radius = 150.0) {
  Detection d;
  d.id = id;
  d.x_mm = x;
  d.y_mm = y;
  d.radius_mm = radius;
  return d;
}

TEST(Tracker, EstimatesTheVelocityOfARobotMovingStraight) {
  TrackerParams p;
  p.sigma_acceleration_mm_s2 = 100.0;  // a robot known to hold its speed: a smooth estimate
  Tracker tracker(p);
  std::mt19937_64 rng(16);
  std::normal_distribution<double> noise(0.0, 15.0);
  // 10 Hz detections of a robot at (400, -250) mm/s, no id, no velocity.
  for (int k = 0; k <= 30; ++k) {
    const double t = 0.1 * k;
    const Detection d = at(500.0 + 400.0 * t + noise(rng), 1500.0 - 250.0 * t + noise(rng));
    tracker.update(t, {&d, 1});
  }
  const auto tracks = tracker.predict(3.05);
  ASSERT_EQ(tracks.size(), 1u);
  const TrackOutput& o = tracks[0];
  EXPECT_NEAR(o.vx_mm_s, 400.0, 3.0 * o.sigma_velocity_mm_s);
  EXPECT_NEAR(o.vy_mm_s, -250.0, 3.0 * o.sigma_velocity_mm_s);
  EXPECT_LT(o.sigma_velocity_mm_s, 30.0);
  // Predicted 50 ms ahead of the last detection.
  EXPECT_NEAR(o.x_mm, 500.0 + 400.0 * 3.05, 3.0 * o.sigma_position_mm + 5.0);
  EXPECT_NEAR(o.y_mm, 1500.0 - 250.0 * 3.05, 3.0 * o.sigma_position_mm + 5.0);
  EXPECT_EQ(o.updates, 31u);
  EXPECT_EQ(o.track_id, 1);
  EXPECT_FALSE(o.stale);
  EXPECT_NEAR(o.grown_radius_mm, 150.0 + 2.0 * o.sigma_position_mm, 1e-9);
  EXPECT_LT(o.sigma_position_mm, 15.0);  // better than one detection
  EXPECT_EQ(tracker.counters().started, 1u);
  EXPECT_EQ(tracker.counters().associated, 30u);
}

// A robot that turns round at the end of its way (300 mm/s, then back at 300 mm/s): with the
// manoeuvre detection the estimate points back within 0.3 s of the turn; without it, with the
// same smooth model, it still points the old way (the soak found the robot driving on into an
// opponent it believed was moving away).
TEST(Tracker, ManoeuvreDetectionFollowsARobotTurningRound) {
  const auto first_back_s = [](double chi2) {
    TrackerParams p;
    p.manoeuvre_chi2 = chi2;
    Tracker tracker(p);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 15.0);
    for (int k = 0; k <= 40; ++k) {
      const double t = 0.1 * k;
      const double x = t <= 2.0 ? 500.0 + 300.0 * t : 1100.0 - 300.0 * (t - 2.0);
      const Detection d = at(x + noise(rng), 1000.0 + noise(rng));
      tracker.update(t, {&d, 1});
      const auto tracks = tracker.predict(t);
      if (t > 2.0 && tracks.size() == 1 && tracks[0].vx_mm_s < -100.0) return t - 2.0;
    }
    return 1e9;
  };
  EXPECT_LE(first_back_s(13.82), 0.3 + 1e-9);  // χ²(2) at 99.9 %
  EXPECT_GT(first_back_s(0.0), 0.3 + 1e-9);
}

// With the default (agile) model the estimate is rougher but stays consistent with its σ.
TEST(Tracker, VelocityErrorStaysWithinItsSigma) {
  Tracker tracker(TrackerParams{});
  std::mt19937_64 rng(61);
  std::normal_distribution<double> noise(0.0, 15.0);
  int inside = 0, total = 0;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    const Detection d = at(500.0 + 100.0 * t + noise(rng), 1000.0 + noise(rng));
    tracker.update(t, {&d, 1});
    const auto tr = tracker.predict(t);
    ASSERT_EQ(tr.size(), 1u);
    if (k >= 10) {
      ++total;
      inside += std::abs(tr[0].vx_mm_s - 100.0) <= 2.0 * tr[0].sigma_velocity_mm_s;
    }
  }
  EXPECT_GE(inside, total * 9 / 10) << inside << " of " << total;
}

TEST(Tracker, UsesTheDetectorsVelocity) {
  Tracker tracker(TrackerParams{});
  Detection d = at(1000.0, 1000.0);
  d.has_velocity = true;
  d.vx_mm_s = 300.0;
  d.vy_mm_s = 100.0;
  tracker.update(0.0, {&d, 1});
  const auto tracks = tracker.predict(0.2);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_NEAR(tracks[0].x_mm, 1060.0, 1e-9);
  EXPECT_NEAR(tracks[0].y_mm, 1020.0, 1e-9);
  EXPECT_DOUBLE_EQ(tracks[0].vx_mm_s, 300.0);
}

TEST(Tracker, NearestNeighbourKeepsTwoRobotsApartAndGatesNewOnes) {
  Tracker tracker(TrackerParams{});
  // Two robots 1 m apart moving in parallel; detections listed in alternating order.
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    const std::vector<Detection> ds =
        k % 2 == 0 ? std::vector{at(300.0 + 300 * t, 500.0), at(300.0 + 300 * t, 1500.0)}
                   : std::vector{at(300.0 + 300 * t, 1500.0), at(300.0 + 300 * t, 500.0)};
    tracker.update(t, ds);
  }
  auto tracks = tracker.predict(2.0);
  ASSERT_EQ(tracks.size(), 2u);
  for (const TrackOutput& o : tracks) {
    EXPECT_NEAR(o.y_mm, o.track_id == 1 ? 500.0 : 1500.0, 1.0);
    EXPECT_NEAR(o.vx_mm_s, 300.0, 1.0);
    EXPECT_EQ(o.updates, 21u);
  }
  // A detection far from both (outside the gate) is a third robot.
  const Detection far = at(2500.0, 1000.0);
  tracker.update(2.1, {&far, 1});
  tracks = tracker.predict(2.1);
  EXPECT_EQ(tracks.size(), 3u);
  EXPECT_EQ(tracker.counters().started, 3u);
}

TEST(Tracker, IdsKeepCrossingRobotsApart) {
  Tracker tracker(TrackerParams{});
  // Robots 1 and 2 swap places along x; by position alone they would be confused at the
  // crossing, ids keep them.
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    const Detection ds[2] = {at(500.0 + 1000.0 * t, 1000.0 + 5.0, 7),
                             at(2500.0 - 1000.0 * t, 1000.0 - 5.0, 3)};
    tracker.update(t, ds);
  }
  const auto tracks = tracker.predict(2.0);
  ASSERT_EQ(tracks.size(), 2u);
  for (const TrackOutput& o : tracks) {
    if (o.detector_id == 7) {
      EXPECT_NEAR(o.x_mm, 2500.0, 1.0);
      EXPECT_NEAR(o.vx_mm_s, 1000.0, 1.0);
    } else {
      EXPECT_EQ(o.detector_id, 3);
      EXPECT_NEAR(o.x_mm, 500.0, 1.0);
      EXPECT_NEAR(o.vx_mm_s, -1000.0, 1.0);
    }
  }
}

TEST(Tracker, StaleTrackGrowsAtTopSpeedThenIsDropped) {
  TrackerParams p;
  p.stale_s = 0.5;
  p.drop_s = 2.0;
  p.max_speed_mm_s = 1200.0;
  Tracker tracker(p);
  Detection d = at(1000.0, 1000.0);
  d.has_velocity = true;
  d.vx_mm_s = 200.0;
  tracker.update(0.0, {&d, 1});
  // Fresh: extrapolated at its velocity.
  auto tr = tracker.predict(0.4);
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_NEAR(tr[0].x_mm, 1080.0, 1e-9);
  EXPECT_FALSE(tr[0].stale);
  // Stale: the centre stays where it was at stale_s, velocity 0, the radius grows at top speed.
  tr = tracker.predict(1.0);
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_TRUE(tr[0].stale);
  EXPECT_NEAR(tr[0].x_mm, 1100.0, 1e-9);
  EXPECT_EQ(tr[0].vx_mm_s, 0.0);
  const double r1 = tr[0].grown_radius_mm;
  tr = tracker.predict(1.5);
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_NEAR(tr[0].x_mm, 1100.0, 1e-9);
  EXPECT_NEAR(tr[0].grown_radius_mm - r1, 1200.0 * 0.5, 1e-9);
  // The grown disc still holds every place the robot can have reached.
  EXPECT_GE(tr[0].grown_radius_mm, 150.0 + 1200.0 * 1.0);
  EXPECT_NEAR(tr[0].age_s, 1.5, 1e-12);
  tr = tracker.predict(2.01);
  EXPECT_EQ(tr.size(), 0u);
  EXPECT_EQ(tracker.counters().dropped, 1u);
  EXPECT_EQ(tracker.size(), 0u);
}

TEST(Tracker, FourTracksAtMostAndStaleOnesAreReplaced) {
  Tracker tracker(TrackerParams{});
  const Detection ds[5] = {at(0, 0), at(1000, 0), at(2000, 0), at(3000, 0), at(0, 2000)};
  tracker.update(0.0, ds);
  EXPECT_EQ(tracker.size(), 4u);
  EXPECT_EQ(tracker.counters().ignored_full, 1u);
  // Later, three are seen again; the unseen one goes stale and a new robot takes its slot.
  tracker.update(0.6, {ds, 3});
  const Detection fresh = at(1500, 1800);
  tracker.update(0.7, {&fresh, 1});
  EXPECT_EQ(tracker.counters().started, 5u);
  const auto tr = tracker.predict(0.7);
  ASSERT_EQ(tr.size(), 4u);
  bool found = false;
  for (const TrackOutput& o : tr) found = found || (o.track_id == 5 && o.x_mm == 1500.0);
  EXPECT_TRUE(found);
}

TEST(Tracker, InvalidAndLateDetectionsAreCountedAndIgnored) {
  Tracker tracker(TrackerParams{});
  Detection bad[3] = {at(NAN, 0), at(0, 0, -1, 0.0), at(100, 100)};
  bad[2].has_velocity = true;
  bad[2].vx_mm_s = INFINITY;
  tracker.update(0.0, bad);
  EXPECT_EQ(tracker.counters().invalid, 3u);
  EXPECT_EQ(tracker.size(), 0u);
  const Detection d = at(500, 500, 2);
  tracker.update(1.0, {&d, 1});
  tracker.update(0.9, {&d, 1});  // older than the track's last update
  EXPECT_EQ(tracker.counters().ignored_late, 1u);
  EXPECT_EQ(tracker.size(), 1u);
  tracker.update(NAN, {&d, 1});
  EXPECT_EQ(tracker.counters().invalid, 4u);
}

}  // namespace
