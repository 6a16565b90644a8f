// nav::sensing's simulated localisation and detector, their `sim:` spelling, and the pose
// filter fed by the simulated localisation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "nav/core/error.hpp"
#include "nav/estimate/pose_filter.hpp"
#include "nav/sensing/convert.hpp"
#include "nav/sensing/sim_sensors.hpp"
#include "nav/yamlio/reader.hpp"

namespace {

using namespace nav::sensing;
using nav::geometry::Pose;

TEST(SimLocalisation, RateLatencyAndNoise) {
  LocalisationSimParams p;  // 10 Hz, 5 mm, 0.5°, 50 ms
  SimLocalisation loc(p, 1);
  const Pose truth{1000.0, 500.0, 0.3};
  int n = 0;
  double sum = 0, sum2 = 0;
  for (int k = 0; k <= 10000; ++k) {  // 100 s at 100 Hz
    const double t = 0.01 * k;
    PoseMessage m;
    if (!loc.step(t, truth, m)) continue;
    ++n;
    EXPECT_NEAR(t - m.t_s, 0.05, 1e-9);  // samples at cycle times: exactly the latency
    EXPECT_TRUE(m.has_theta);
    EXPECT_EQ(m.sigma_xy_mm, 5.0);
    sum += m.x_mm - truth.x_mm;
    sum2 += (m.x_mm - truth.x_mm) * (m.x_mm - truth.x_mm);
  }
  EXPECT_NEAR(n, 1000, 1);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.5);  // 3σ of the mean: 0.47
  EXPECT_NEAR(sd, 5.0, 0.4);
  EXPECT_EQ(loc.stats().dropped, 0u);
}

TEST(SimLocalisation, DropoutsOutliersOutageAndBurst) {
  LocalisationSimParams p;
  p.dropout = 0.3;
  p.outliers = 0.1;
  p.outage = {20.0, 3.0};
  p.outlier_burst = {40.0, 1.0};
  SimLocalisation loc(p, 2);
  const Pose truth{1000.0, 500.0, 0.3};
  int n = 0, wild = 0, in_burst = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = 0.01 * k;
    PoseMessage m;
    if (!loc.step(t, truth, m)) continue;
    ++n;
    EXPECT_FALSE(m.t_s >= 20.0 && m.t_s < 23.0) << m.t_s;  // the outage
    const double err = std::hypot(m.x_mm - truth.x_mm, m.y_mm - truth.y_mm);
    if (m.t_s >= 40.0 && m.t_s < 41.0) {
      ++in_burst;
      EXPECT_GT(err, 250.0);
    }
    wild += err > 250.0;
  }
  // 2,001 samples, 30 lost inside the outage; of the rest 70 % delivered, 10 % of those wild.
  const double expected = (2001 - 30) * 0.7;
  EXPECT_NEAR(n, expected, 3 * std::sqrt(expected * 0.3));
  EXPECT_NEAR(wild - in_burst, 0.1 * n, 3 * std::sqrt(0.1 * 0.9 * n) + 10);
  EXPECT_GT(in_burst, 3);
  EXPECT_EQ(loc.stats().delivered, static_cast<std::uint64_t>(n));
}

TEST(SimLocalisation, SameSeedSameMessages) {
  LocalisationSimParams p;
  p.dropout = 0.2;
  SimLocalisation a(p, 99), b(p, 99), c(p, 100);
  bool differs = false;
  for (int k = 0; k < 500; ++k) {
    PoseMessage ma, mb, mc;
    const Pose truth{0.0, 0.01 * k, 0.0};
    const bool ga = a.step(0.01 * k, truth, ma), gb = b.step(0.01 * k, truth, mb);
    const bool gc = c.step(0.01 * k, truth, mc);
    ASSERT_EQ(ga, gb);
    if (ga) {
      EXPECT_EQ(ma.x_mm, mb.x_mm);
    }
    differs = differs || ga != gc || (ga && ma.x_mm != mc.x_mm);
  }
  EXPECT_TRUE(differs);
}

TEST(SimDetector, MissesNoiseIdsAndLatency) {
  DetectorSimParams p;  // 10 Hz, 15 mm, 80 ms, 10 % misses
  SimDetector det(p, 3);
  const SimRobot robots[2] = {{1, 2000.0, 1000.0, 160.0, 100.0, 0.0},
                              {2, 500.0, 1500.0, 150.0, 0.0, 0.0}};
  int reports = 0, seen = 0;
  for (int k = 0; k <= 10000; ++k) {
    const double t = 0.01 * k;
    RobotsMessage m;
    if (!det.step(t, robots, m)) continue;
    ++reports;
    EXPECT_NEAR(t - m.t_s, 0.08, 1e-9);
    for (std::size_t i = 0; i < m.count; ++i) {
      ++seen;
      const SimRobot& s = robots[m.robots[i].id - 1];
      EXPECT_LT(std::hypot(m.robots[i].x_mm - s.x_mm, m.robots[i].y_mm - s.y_mm), 100.0);
      EXPECT_EQ(m.robots[i].radius_mm, s.radius_mm);
      EXPECT_FALSE(m.robots[i].has_velocity);
    }
  }
  EXPECT_NEAR(reports, 1000, 1);
  EXPECT_NEAR(seen, 0.9 * 2 * reports, 3 * std::sqrt(0.09 * 2 * reports));
  EXPECT_NEAR(static_cast<double>(det.stats().missed), 0.1 * 2 * reports,
              3 * std::sqrt(0.09 * 2 * reports) + 2);
  // Without ids, with velocities.
  p.ids = false;
  p.velocity = true;
  p.miss_rate = 0.0;
  SimDetector det2(p, 4);
  RobotsMessage m;
  ASSERT_TRUE([&] {
    for (int k = 0; k <= 20; ++k) {
      if (det2.step(0.01 * k, robots, m)) return true;
    }
    return false;
  }());
  ASSERT_EQ(m.count, 2u);
  EXPECT_EQ(m.robots[0].id, -1);
  EXPECT_TRUE(m.robots[0].has_velocity);
  EXPECT_NEAR(m.robots[0].vx_mm_s, 100.0, 250.0);
}

YAML::Node parse(const std::string& text) { return nav::yamlio::parse(text, "params.yaml"); }

TEST(SimSensorsYaml, ReadsTheIssuesSpelling) {
  const YAML::Node root = parse(R"(sim:
  latency_s: 0.06
  localisation: {rate_hz: 10, sigma_mm: 5, sigma_deg: 0.5, latency_s: 0.05, dropout: 0.0, outliers: 0.0}
  detector: {rate_hz: 10, sigma_mm: 15, latency_s: 0.08, miss_rate: 0.1}
)");
  const nav::yamlio::Reader r("params.yaml");
  const SimSensorsConfig c = read_sim_sensors(r, root["sim"]);
  EXPECT_TRUE(c.localisation_enabled);
  EXPECT_TRUE(c.detector_enabled);
  EXPECT_EQ(c.localisation.rate_hz, 10.0);
  EXPECT_EQ(c.localisation.sigma_deg, 0.5);
  EXPECT_EQ(c.localisation.latency_s, 0.05);
  EXPECT_EQ(c.detector.sigma_mm, 15.0);
  EXPECT_EQ(c.detector.miss_rate, 0.1);
  const YAML::Node more = parse(R"(sim:
  localisation: {outage: [12, 3], outlier_burst: [20, 0.5], theta: false}
)");
  const SimSensorsConfig d = read_sim_sensors(r, more["sim"]);
  EXPECT_FALSE(d.detector_enabled);
  EXPECT_EQ(d.localisation.outage.start_s, 12.0);
  EXPECT_EQ(d.localisation.outage.duration_s, 3.0);
  EXPECT_FALSE(d.localisation.theta);
}

std::string error_of(const std::string& text) {
  try {
    const YAML::Node root = parse(text);
    (void)read_sim_sensors(nav::yamlio::Reader("params.yaml"), root["sim"]);
  } catch (const nav::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SimSensorsYaml, ErrorsNameTheFileLineAndColumn) {
  EXPECT_EQ(error_of("sim:\n  detector: {miss_rate: 1.5}\n"),
            "params.yaml:2:25: error: sim.detector.miss_rate must be a probability 0..1");
  EXPECT_EQ(error_of("sim:\n  localisation: {rate: 10}\n"),
            "params.yaml:2:18: error: unknown key 'rate' in sim.localisation: expected one of "
            "rate_hz, sigma_mm, sigma_deg, latency_s, dropout, outliers, outlier_mm, theta, "
            "outage, outlier_burst");
  EXPECT_EQ(error_of("sim:\n  localisation: {sigma_mm: 0}\n"),
            "params.yaml:2:28: error: sim.localisation.sigma_mm must be positive, got 0");
  EXPECT_EQ(error_of("sim:\n  localisation: {outage: [1]}\n"),
            "params.yaml:2:26: error: sim.localisation.outage must be [start_s, duration_s]");
}

// The filter on a robot driving a circle with a 1 % wheel-scale error and noisy encoders,
// localised at 10 Hz (σ 5 mm, 50 ms latency): the estimate stays within 15 mm of the truth,
// while dead reckoning alone drifts far off.
TEST(SimLocalisation, FilterKeepsTheEstimateWithin15mm) {
  LocalisationSimParams lp;
  SimLocalisation loc(lp, 5);
  nav::estimate::PoseFilterParams fp;
  fp.wheel_base_mm = 300.0;
  fp.wheel_variance_mm2_per_mm = 0.05;
  auto filter = std::make_unique<nav::estimate::PoseFilter>(fp, Pose{500.0, 1000.0, 0.0}, 0.0);
  nav::estimate::PoseFilter dead_reckoning(fp, Pose{500.0, 1000.0, 0.0}, 0.0);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> unit(0.0, 1.0);
  Pose truth{500.0, 1000.0, 0.0};
  double worst = 0.0;
  for (int k = 1; k <= 3000; ++k) {  // 30 s
    const double t = 0.01 * k;
    const double dl = 2.8, dr = 3.2;  // 300 mm/s on a 2.25 m circle
    const double ds = 0.5 * (dl + dr), dth = (dr - dl) / fp.wheel_base_mm;
    const double chord = ds * std::sin(0.5 * dth) / (0.5 * dth);
    truth.x_mm += chord * std::cos(truth.theta_rad + 0.5 * dth);
    truth.y_mm += chord * std::sin(truth.theta_rad + 0.5 * dth);
    truth.theta_rad += dth;
    const double ml = dl * 1.01 + 0.05 * unit(rng), mr = dr + 0.05 * unit(rng);
    filter->predict({t, ml, mr});
    dead_reckoning.predict({t, ml, mr});
    PoseMessage m;
    if (loc.step(t, truth, m)) filter->correct(to_measurement(m));
    if (t > 1.0) {
      worst = std::max(
          worst, std::hypot(truth.x_mm - filter->pose().x_mm, truth.y_mm - filter->pose().y_mm));
    }
  }
  const double drift =
      std::hypot(truth.x_mm - dead_reckoning.pose().x_mm, truth.y_mm - dead_reckoning.pose().y_mm);
  std::printf("worst estimate error %.1f mm (dead reckoning ends %.0f mm off)\n", worst, drift);
  EXPECT_LE(worst, 15.0);
  EXPECT_GT(drift, 100.0);
  // A 99 % gate on consistent measurements rejects about 1 % of them.
  EXPECT_LE(filter->counters().rejected_gate, filter->counters().accepted / 50);
  EXPECT_EQ(filter->estimate().status, nav::estimate::LocalisationStatus::localised);
}

}  // namespace
