// nav::estimate::PoseFilter against closed-form cases (docs/sensing.md).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "nav/estimate/pose_filter.hpp"

namespace {

using nav::estimate::LocalisationStatus;
using nav::estimate::MeasurementVerdict;
using nav::estimate::OdometryIncrement;
using nav::estimate::PoseFilter;
using nav::estimate::PoseFilterParams;
using nav::estimate::PoseMeasurement;
using nav::geometry::Pose;

constexpr double kPi = std::numbers::pi;

PoseFilterParams params() {
  PoseFilterParams p;
  p.wheel_base_mm = 300.0;
  return p;
}

std::unique_ptr<PoseFilter> make(const PoseFilterParams& p, Pose start = {}, double t = 0.0) {
  return std::make_unique<PoseFilter>(p, start, t);
}

PoseMeasurement xy(double t, double x, double y, double sigma) {
  PoseMeasurement m;
  m.t_s = t;
  m.x_mm = x;
  m.y_mm = y;
  m.sigma_xy_mm = sigma;
  return m;
}

TEST(ChiSquare, QuantilesOfTheGate) {
  EXPECT_NEAR(nav::estimate::chi_square_quantile(2, 0.99), 9.2103, 1e-4);
  EXPECT_NEAR(nav::estimate::chi_square_quantile(3, 0.99), 11.3449, 1e-4);
  EXPECT_NEAR(nav::estimate::chi_square_quantile(3, 0.95), 7.8147, 1e-4);
  EXPECT_TRUE(std::isnan(nav::estimate::chi_square_quantile(4, 0.99)));
  EXPECT_TRUE(std::isnan(nav::estimate::chi_square_quantile(2, 1.0)));
}

TEST(PoseFilter, StaticRobotMeasuredNTimesDividesTheVarianceByN) {
  PoseFilterParams p = params();
  p.initial_sigma_xy_mm = 1e4;  // a vague prior: the measurements decide
  p.gate_probability = 0.999999;
  auto f = make(p);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 5.0);
  const int n = 50;
  double sum_x = 0, sum_y = 0;
  for (int i = 1; i <= n; ++i) {
    f->predict({0.01 * i, 0.0, 0.0});  // standing still: no process noise
    const PoseMeasurement m = xy(0.01 * i, 100.0 + noise(rng), -50.0 + noise(rng), 5.0);
    sum_x += m.x_mm;
    sum_y += m.y_mm;
    ASSERT_EQ(f->correct(m), MeasurementVerdict::accepted);
  }
  // Information adds up: 1/σ² = 1/σ0² + n/σm², mean = the information-weighted average.
  const double info = 1.0 / (1e4 * 1e4) + n / 25.0;
  EXPECT_NEAR(f->covariance()(0, 0), 1.0 / info, 1e-9);
  EXPECT_NEAR(f->covariance()(1, 1), 1.0 / info, 1e-9);
  EXPECT_NEAR(f->covariance()(0, 0), 25.0 / n, 25.0 / n * 1e-5);
  EXPECT_NEAR(f->pose().x_mm, (sum_x / 25.0) / info, 1e-6);
  EXPECT_NEAR(f->pose().y_mm, (sum_y / 25.0) / info, 1e-6);
  EXPECT_EQ(f->counters().accepted, static_cast<std::uint64_t>(n));
  EXPECT_EQ(f->estimate().status, LocalisationStatus::localised);
}

// Drives an arc at 100 Hz; `feed(k, filter)` is called after odometry step k (time 0.01 k).
template <typename Feed>
std::unique_ptr<PoseFilter> drive(int steps, Feed&& feed) {
  auto f = make(params(), Pose{200.0, 300.0, 0.3});
  for (int k = 1; k <= steps; ++k) {
    // Accelerating, turning left then right: every step different.
    const double left = 3.0 + 0.02 * k, right = 3.5 + 0.03 * k - 0.001 * k * k;
    f->predict({0.01 * k, left, right});
    feed(k, *f);
  }
  return f;
}

void expect_same(const PoseFilter& a, const PoseFilter& b, double tol) {
  EXPECT_NEAR(a.pose().x_mm, b.pose().x_mm, tol);
  EXPECT_NEAR(a.pose().y_mm, b.pose().y_mm, tol);
  EXPECT_NEAR(a.pose().theta_rad, b.pose().theta_rad, tol);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.covariance()(i, j), b.covariance()(i, j), tol);
  }
}

PoseMeasurement pose_at(double t, double x, double y, double theta) {
  PoseMeasurement m = xy(t, x, y, 4.0);
  m.has_theta = true;
  m.theta_rad = theta;
  m.sigma_theta_rad = 0.02;
  return m;
}

// The dead-reckoned pose after step k, displaced by (dx, dy, dθ): a measurement the gate accepts.
PoseMeasurement near_track(int k, double t, double dx, double dy, double dth, bool theta) {
  Pose p;
  drive(k, [&](int i, PoseFilter& f) {
    if (i == k) p = f.pose();
  });
  PoseMeasurement m = theta ? pose_at(t, p.x_mm + dx, p.y_mm + dy, p.theta_rad + dth)
                            : xy(t, p.x_mm + dx, p.y_mm + dy, 6.0);
  return m;
}

TEST(PoseFilter, DelayedMeasurementGivesTheSameEstimateAsInOrder) {
  // At an odometry time: in order (right after step 30) and 150 ms late (after step 45).
  const PoseMeasurement m = near_track(30, 0.30, 8.0, -6.0, 0.02, true);
  auto in_order = drive(80, [&](int k, PoseFilter& f) {
    if (k == 30) {
      EXPECT_EQ(f.correct(m), MeasurementVerdict::accepted);
    }
  });
  auto late = drive(80, [&](int k, PoseFilter& f) {
    if (k == 45) {
      EXPECT_EQ(f.correct(m), MeasurementVerdict::accepted);
    }
  });
  expect_same(*in_order, *late, 1e-9);
  EXPECT_EQ(late->counters().replays, 1u);
  EXPECT_EQ(late->counters().replayed_steps, 15u);
  EXPECT_EQ(in_order->counters().replays, 0u);
  // The measurement moved the estimate (the test is not vacuous).
  auto none = drive(80, [](int, PoseFilter&) {});
  EXPECT_GT(std::abs(none->pose().x_mm - late->pose().x_mm), 1.0);
}

TEST(PoseFilter, DelayedMeasurementInsideAnIncrementMatchesEveryArrivalOrder) {
  // Between odometry times (0.305): before the increment that covers it has arrived (newer
  // than the odometry), right after it, and 190 ms late; with a second measurement that
  // arrives before the first one.
  const PoseMeasurement m1 = near_track(30, 0.305, 7.0, 5.0, -0.02, true);
  const PoseMeasurement m2 = near_track(40, 0.402, -6.0, 4.0, 0.0, false);
  auto early = drive(80, [&](int k, PoseFilter& f) {
    if (k == 30) f.correct(m1);  // newer than the odometry: applied, re-applied at step 31
    if (k == 40) f.correct(m2);
  });
  auto after = drive(80, [&](int k, PoseFilter& f) {
    if (k == 31) f.correct(m1);
    if (k == 41) f.correct(m2);
  });
  auto late = drive(80, [&](int k, PoseFilter& f) {
    if (k == 45) f.correct(m2);
    if (k == 49) f.correct(m1);  // 185 ms late, before m2 in time
  });
  expect_same(*early, *after, 1e-9);
  expect_same(*after, *late, 1e-9);
  EXPECT_EQ(late->counters().accepted, 2u);
  EXPECT_EQ(early->counters().accepted, 2u);
  EXPECT_EQ(late->counters().verdict_changes, 0u);
  auto none = drive(80, [](int, PoseFilter&) {});
  EXPECT_GT(std::abs(none->pose().x_mm - late->pose().x_mm), 1.0);
}

TEST(PoseFilter, TooOldMeasurementsAreRejectedAndCounted) {
  auto f = drive(50, [](int, PoseFilter&) {});
  const Pose before = f->pose();
  EXPECT_EQ(f->correct(pose_at(0.50 - 0.21, 0, 0, 0)), MeasurementVerdict::rejected_too_old);
  EXPECT_EQ(f->correct(pose_at(-1.0, 0, 0, 0)), MeasurementVerdict::rejected_too_old);
  EXPECT_EQ(f->counters().rejected_too_old, 2u);
  EXPECT_EQ(f->pose().x_mm, before.x_mm);
  PoseMeasurement bad = xy(0.5, NAN, 0, 5);
  EXPECT_EQ(f->correct(bad), MeasurementVerdict::rejected_invalid);
  bad = xy(0.5, 0, 0, 0.0);
  EXPECT_EQ(f->correct(bad), MeasurementVerdict::rejected_invalid);
  f->predict({0.51, NAN, 1.0});
  EXPECT_EQ(f->counters().rejected_invalid, 3u);
  EXPECT_EQ(f->pose().x_mm, before.x_mm);
}

TEST(PoseFilter, HistoryRingKeepsOnlyItsCapacity) {
  PoseFilterParams p = params();
  p.max_delay_s = 10.0;  // the ring, not the delay, limits here
  auto f = make(p);
  const int steps = static_cast<int>(PoseFilter::kHistory) + 20;
  for (int k = 1; k <= steps; ++k) f->predict({0.001 * k, 1.0, 1.0});
  EXPECT_EQ(f->history_size(), PoseFilter::kHistory);
  EXPECT_EQ(f->correct(xy(0.001 * 10, 10, 0, 5)), MeasurementVerdict::rejected_too_old);
  EXPECT_EQ(f->correct(xy(0.001 * (steps - 100), f->pose().x_mm - 100.0, 0, 5)),
            MeasurementVerdict::accepted);
}

TEST(PoseFilter, ChiSquareGateRejectsOutliers) {
  PoseFilterParams p = params();
  p.initial_sigma_xy_mm = 5.0;
  auto f = make(p, Pose{1000.0, 1000.0, 0.0});
  f->predict({0.01, 0, 0});
  // σ of the innovation: √(25 + 25) = 7.07 mm per axis. 20 mm: d² = 8 < 9.21 accepted.
  EXPECT_EQ(f->correct(xy(0.01, 1020.0, 1000.0, 5.0)), MeasurementVerdict::accepted);
  const Pose before = f->pose();
  const auto cov_before = f->covariance();
  // Now σ_prior ≈ 3.5 mm: 40 mm away is far outside the gate.
  EXPECT_EQ(f->correct(xy(0.01, before.x_mm + 40.0, 1000.0, 5.0)),
            MeasurementVerdict::rejected_gate);
  EXPECT_EQ(f->pose().x_mm, before.x_mm);
  EXPECT_EQ(f->covariance(), cov_before);
  EXPECT_EQ(f->counters().rejected_gate, 1u);
  // With θ the 3-dof gate: a heading 30° off at σ 1° is rejected.
  PoseMeasurement m = pose_at(0.01, before.x_mm, 1000.0, 30.0 * kPi / 180.0);
  m.sigma_theta_rad = kPi / 180.0;
  EXPECT_EQ(f->correct(m), MeasurementVerdict::rejected_gate);
  EXPECT_NEAR(f->gate_2dof(), 9.2103, 1e-4);
  EXPECT_NEAR(f->gate_3dof(), 11.3449, 1e-4);
}

// A robot truly 60 mm off the pose it was told (σ 5 mm): every measurement is outside the gate.
// After relocalise_after of them in a row that agree with each other the estimate moves to
// them; outliers in random directions, as many in a row, never do that.
TEST(PoseFilter, RelocalisesAfterAgreeingRejectionsNotAfterRandomOutliers) {
  PoseFilterParams p = params();
  auto f = make(p, Pose{1000.0, 1000.0, 0.0});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 5.0);
  double t = 0.0;
  for (int k = 0; k < p.relocalise_after - 1; ++k) {
    t += 0.1;
    f->predict({t, 0, 0});
    EXPECT_EQ(f->correct(xy(t, 1060.0 + noise(rng), 1000.0 + noise(rng), 5.0)),
              MeasurementVerdict::rejected_gate);
  }
  EXPECT_NEAR(f->pose().x_mm, 1000.0, 1e-9);
  t += 0.1;
  f->predict({t, 0, 0});
  EXPECT_EQ(f->correct(xy(t, 1060.0 + noise(rng), 1000.0 + noise(rng), 5.0)),
            MeasurementVerdict::accepted);
  EXPECT_NEAR(f->pose().x_mm, 1060.0, 15.0);
  EXPECT_NEAR(f->pose().y_mm, 1000.0, 15.0);
  EXPECT_EQ(f->counters().relocalised, 1u);
  // From now on the measurements are accepted as usual.
  t += 0.1;
  f->predict({t, 0, 0});
  EXPECT_EQ(f->correct(xy(t, 1060.0, 1000.0, 5.0)), MeasurementVerdict::accepted);

  // Outliers 300 mm off in random directions, twenty in a row: all rejected, no relocalisation.
  auto g = make(p, Pose{1000.0, 1000.0, 0.0});
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  t = 0.0;
  for (int k = 0; k < 20; ++k) {
    t += 0.1;
    g->predict({t, 0, 0});
    const double a = angle(rng);
    EXPECT_EQ(g->correct(xy(t, 1000.0 + 300.0 * std::cos(a), 1000.0 + 300.0 * std::sin(a), 5.0)),
              MeasurementVerdict::rejected_gate);
  }
  EXPECT_EQ(g->counters().relocalised, 0u);
  EXPECT_NEAR(g->pose().x_mm, 1000.0, 1e-9);

  // Off (0): never.
  p.relocalise_after = 0;
  auto h = make(p, Pose{1000.0, 1000.0, 0.0});
  t = 0.0;
  for (int k = 0; k < 20; ++k) {
    t += 0.1;
    h->predict({t, 0, 0});
    h->correct(xy(t, 1060.0, 1000.0, 5.0));
  }
  EXPECT_EQ(h->counters().relocalised, 0u);
}

TEST(PoseFilter, HeadingWrapsAcrossPi) {
  PoseFilterParams p = params();
  p.initial_sigma_theta_rad = 0.05;
  auto f = make(p, Pose{0, 0, kPi - 0.01});
  PoseMeasurement m = pose_at(0.0, 0, 0, -kPi + 0.01);  // 0.02 rad away, across ±π
  m.sigma_theta_rad = 0.05;
  ASSERT_EQ(f->correct(m), MeasurementVerdict::accepted);
  // Equal variances: the midpoint, which is ±π (not 0, the naive average).
  EXPECT_NEAR(std::abs(f->pose().theta_rad), kPi, 1e-9);
  EXPECT_NEAR(f->covariance()(2, 2), 0.05 * 0.05 / 2.0, 1e-12);
  // Turning keeps θ in [-π, π].
  for (int k = 1; k <= 200; ++k) f->predict({0.01 * k, -5.0, 5.0});
  EXPECT_LE(std::abs(f->pose().theta_rad), kPi);
}

TEST(PoseFilter, SigmaGrowsWithoutMeasurementsAndTheStatusSaysSo) {
  PoseFilterParams p = params();
  p.initial_sigma_xy_mm = 0.0;
  p.initial_sigma_theta_rad = 0.0;
  auto f = make(p);
  ASSERT_EQ(f->correct(xy(0.0, 0, 0, 1.0)), MeasurementVerdict::accepted);
  EXPECT_EQ(f->estimate().status, LocalisationStatus::localised);
  double last_sy = 0;
  for (int k = 1; k <= 200; ++k) {
    f->predict({0.01 * k, 5.0, 5.0});  // straight along x, 1 m in 2 s
    const auto e = f->estimate();
    EXPECT_GE(e.sigma_y_mm, last_sy);
    last_sy = e.sigma_y_mm;
    EXPECT_EQ(e.status, 0.01 * k <= p.localised_timeout_s ? LocalisationStatus::localised
                                                          : LocalisationStatus::dead_reckoning)
        << k;
  }
  // Along the track, x has the variance of the travel: each wheel k·L, their mean k·L/2.
  EXPECT_NEAR(f->covariance()(0, 0), p.wheel_variance_mm2_per_mm * 1000.0 / 2.0, 1e-9);
  EXPECT_GT(f->estimate().sigma_y_mm, f->estimate().sigma_x_mm);  // heading error dominates
  EXPECT_NEAR(f->estimate().since_measurement_s, 2.0, 1e-9);
  EXPECT_NEAR(f->pose().x_mm, 1000.0, 1e-9);
}

TEST(PoseFilter, NeverLocalisedIsDeadReckoning) {
  auto f = make(params());
  EXPECT_EQ(f->estimate().status, LocalisationStatus::dead_reckoning);
  EXPECT_TRUE(std::isinf(f->estimate().since_measurement_s));
}

// Seeded Monte Carlo: the truth follows the model's own noise (each wheel's travel with
// variance k·|travel|), the filter sees the noisy odometry and late measurements; the
// normalized estimation error squared averages its 3 degrees of freedom when consistent.
TEST(PoseFilter, RandomizedConsistencyNeesNearThree) {
  const bool long_run = std::getenv("NAV_LONG_TESTS") != nullptr;
  const int runs = long_run ? 2000 : 300;
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  PoseFilterParams p = params();
  p.wheel_variance_mm2_per_mm = 0.05;
  p.turn_variance_rad2_per_rad = 0.0;
  p.initial_sigma_xy_mm = 3.0;
  p.initial_sigma_theta_rad = 0.01;
  p.gate_probability = 1.0 - 1e-12;  // no gating: NEES must not be cut
  double nees_sum = 0.0;
  auto f = make(p);
  for (int r = 0; r < runs; ++r) {
    Pose truth{1500.0, 1000.0, uni(rng) * 2 * kPi - kPi};
    Pose start = truth;
    start.x_mm += p.initial_sigma_xy_mm * unit(rng);
    start.y_mm += p.initial_sigma_xy_mm * unit(rng);
    start.theta_rad += p.initial_sigma_theta_rad * unit(rng);
    f->reset(start, 0.0);
    std::vector<PoseMeasurement> queue;
    const double vl = 200 + 300 * uni(rng), vr = 200 + 300 * uni(rng);
    for (int k = 1; k <= 300; ++k) {
      const double t = 0.01 * k;
      const double dl = vl * 0.01, dr = vr * 0.01;
      // True wheel travel, then what the encoders report.
      const double tl = dl + std::sqrt(p.wheel_variance_mm2_per_mm * dl) * unit(rng);
      const double tr = dr + std::sqrt(p.wheel_variance_mm2_per_mm * dr) * unit(rng);
      const double ds = 0.5 * (tl + tr), dth = (tr - tl) / p.wheel_base_mm;
      const double chord = ds * std::sin(0.5 * dth) / (0.5 * dth);
      truth.x_mm += chord * std::cos(truth.theta_rad + 0.5 * dth);
      truth.y_mm += chord * std::sin(truth.theta_rad + 0.5 * dth);
      truth.theta_rad += dth;
      f->predict({t, dl, dr});
      if (k % 10 == 0) {  // 10 Hz, position only, delivered 50 ms late
        queue.push_back(xy(t, truth.x_mm + 8.0 * unit(rng), truth.y_mm + 8.0 * unit(rng), 8.0));
      }
      if (!queue.empty() && queue.front().t_s <= t - 0.05 + 1e-9) {
        f->correct(queue.front());
        queue.erase(queue.begin());
      }
    }
    Eigen::Vector3d e(truth.x_mm - f->pose().x_mm, truth.y_mm - f->pose().y_mm,
                      std::remainder(truth.theta_rad - f->pose().theta_rad, 2 * kPi));
    nees_sum += e.dot(f->covariance().ldlt().solve(e));
  }
  const double nees = nees_sum / runs;
  std::printf("NEES over %d runs: %.3f\n", runs, nees);
  // Mean of χ²(3) over n runs: 3 ± 3·√(2/(3n)) at 3σ (0.42 for 300 runs).
  EXPECT_NEAR(nees, 3.0, 3.0 * 3.0 * std::sqrt(2.0 / (3.0 * runs))) << "runs " << runs;
  EXPECT_EQ(f->counters().rejected_gate, 0u);
}

}  // namespace
