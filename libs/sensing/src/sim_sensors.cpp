#include "nav/sensing/sim_sensors.hpp"

#include <cmath>
#include <numbers>

#include "nav/geometry/kinematics.hpp"

namespace nav::sensing {

namespace {

using yamlio::Reader;
constexpr double kDeg = std::numbers::pi / 180.0;

double probability(const Reader& r, const YAML::Node& node, const std::string& what) {
  const double p = r.number(node, what);
  if (!(p >= 0.0 && p <= 1.0)) r.fail(node, what + " must be a probability 0..1");
  return p;
}

SimWindow window(const Reader& r, const YAML::Node& node, const std::string& what) {
  const auto v = r.numbers(node, 2, what, "[start_s, duration_s]");
  if (v[0] < 0.0 || v[1] < 0.0) r.fail(node, what + " must be [start_s, duration_s], both >= 0");
  return {v[0], v[1]};
}

}  // namespace

LocalisationSimParams read_sim_localisation(const Reader& r, const YAML::Node& node) {
  const std::string w = "sim.localisation";
  const auto e = r.mapping(node, w,
                           {"rate_hz", "sigma_mm", "sigma_deg", "latency_s", "dropout", "outliers",
                            "outlier_mm", "theta", "outage", "outlier_burst"});
  LocalisationSimParams p;
  if (const auto* x = Reader::find(e, "rate_hz")) p.rate_hz = r.positive(x->value, w + ".rate_hz");
  if (const auto* x = Reader::find(e, "sigma_mm")) {
    p.sigma_mm = r.positive(x->value, w + ".sigma_mm");  // the messages' σ: must be > 0
  }
  if (const auto* x = Reader::find(e, "sigma_deg")) {
    p.sigma_deg = r.positive(x->value, w + ".sigma_deg");
  }
  if (const auto* x = Reader::find(e, "latency_s")) {
    p.latency_s = r.non_negative(x->value, w + ".latency_s");
  }
  if (const auto* x = Reader::find(e, "dropout"))
    p.dropout = probability(r, x->value, w + ".dropout");
  if (const auto* x = Reader::find(e, "outliers")) {
    p.outliers = probability(r, x->value, w + ".outliers");
  }
  if (const auto* x = Reader::find(e, "outlier_mm")) {
    p.outlier_mm = r.positive(x->value, w + ".outlier_mm");
  }
  if (const auto* x = Reader::find(e, "theta")) p.theta = r.boolean(x->value, w + ".theta");
  if (const auto* x = Reader::find(e, "outage")) p.outage = window(r, x->value, w + ".outage");
  if (const auto* x = Reader::find(e, "outlier_burst")) {
    p.outlier_burst = window(r, x->value, w + ".outlier_burst");
  }
  return p;
}

DetectorSimParams read_sim_detector(const Reader& r, const YAML::Node& node) {
  const std::string w = "sim.detector";
  const auto e = r.mapping(
      node, w,
      {"rate_hz", "sigma_mm", "latency_s", "miss_rate", "ids", "velocity", "sigma_velocity_mm_s"});
  DetectorSimParams p;
  if (const auto* x = Reader::find(e, "rate_hz")) p.rate_hz = r.positive(x->value, w + ".rate_hz");
  if (const auto* x = Reader::find(e, "sigma_mm")) {
    p.sigma_mm = r.non_negative(x->value, w + ".sigma_mm");
  }
  if (const auto* x = Reader::find(e, "latency_s")) {
    p.latency_s = r.non_negative(x->value, w + ".latency_s");
  }
  if (const auto* x = Reader::find(e, "miss_rate")) {
    p.miss_rate = probability(r, x->value, w + ".miss_rate");
  }
  if (const auto* x = Reader::find(e, "ids")) p.ids = r.boolean(x->value, w + ".ids");
  if (const auto* x = Reader::find(e, "velocity"))
    p.velocity = r.boolean(x->value, w + ".velocity");
  if (const auto* x = Reader::find(e, "sigma_velocity_mm_s")) {
    p.sigma_velocity_mm_s = r.non_negative(x->value, w + ".sigma_velocity_mm_s");
  }
  return p;
}

SimSensorsConfig read_sim_sensors(const Reader& r, const YAML::Node& sim) {
  const auto e = r.mapping(sim, "sim", {});
  SimSensorsConfig c;
  if (const auto* x = Reader::find(e, "localisation")) {
    c.localisation_enabled = true;
    c.localisation = read_sim_localisation(r, x->value);
  }
  if (const auto* x = Reader::find(e, "detector")) {
    c.detector_enabled = true;
    c.detector = read_sim_detector(r, x->value);
  }
  return c;
}

SimLocalisation::SimLocalisation(const LocalisationSimParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {}

bool SimLocalisation::step(double now_s, const geometry::Pose& truth, PoseMessage& out) noexcept {
  if (next_sample_s_ < 0.0) next_sample_s_ = now_s;
  if (now_s >= next_sample_s_) {
    // The next sample one period after this one (not after now: the rate holds on average
    // whatever the cycle), but never a backlog of samples.
    next_sample_s_ = std::max(next_sample_s_ + 1.0 / params_.rate_hz, now_s);
    ++stats_.samples;
    // Every sample draws the same random numbers, whatever happens to it: one change of a
    // probability leaves the others' streams alone.
    const double lost = uniform_(rng_), wild = uniform_(rng_), dir = uniform_(rng_);
    const double nx = unit_(rng_), ny = unit_(rng_), nt = unit_(rng_);
    if (lost < params_.dropout || params_.outage.contains(now_s) || queue_.full()) {
      ++stats_.dropped;
    } else {
      PoseMessage m;
      m.t_s = now_s;
      m.x_mm = truth.x_mm + params_.sigma_mm * nx;
      m.y_mm = truth.y_mm + params_.sigma_mm * ny;
      m.has_theta = params_.theta;
      m.theta_rad = geometry::wrap_angle(truth.theta_rad + params_.sigma_deg * kDeg * nt);
      m.sigma_xy_mm = params_.sigma_mm;
      m.sigma_theta_rad = params_.sigma_deg * kDeg;
      if (wild < params_.outliers || params_.outlier_burst.contains(now_s)) {
        ++stats_.outliers;
        const double a = 2.0 * std::numbers::pi * dir;
        m.x_mm += params_.outlier_mm * std::cos(a);
        m.y_mm += params_.outlier_mm * std::sin(a);
      }
      queue_.push(m);
    }
  }
  if (!queue_.pop_due(now_s, params_.latency_s, out)) return false;
  ++stats_.delivered;
  return true;
}

SimDetector::SimDetector(const DetectorSimParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {}

bool SimDetector::step(double now_s, std::span<const SimRobot> truth, RobotsMessage& out) noexcept {
  if (next_sample_s_ < 0.0) next_sample_s_ = now_s;
  if (now_s >= next_sample_s_) {
    next_sample_s_ = std::max(next_sample_s_ + 1.0 / params_.rate_hz, now_s);
    ++stats_.samples;
    RobotsMessage m;
    m.t_s = now_s;
    for (std::size_t i = 0; i < truth.size() && i < kMaxRobots; ++i) {
      const SimRobot& s = truth[i];
      const double miss = uniform_(rng_);
      const double nx = unit_(rng_), ny = unit_(rng_), nvx = unit_(rng_), nvy = unit_(rng_);
      if (miss < params_.miss_rate) {
        ++stats_.missed;
        continue;
      }
      RobotReport& r = m.robots[m.count++];
      r.id = params_.ids ? s.id : -1;
      r.x_mm = s.x_mm + params_.sigma_mm * nx;
      r.y_mm = s.y_mm + params_.sigma_mm * ny;
      r.radius_mm = s.radius_mm;
      r.has_velocity = params_.velocity;
      r.vx_mm_s = params_.velocity ? s.vx_mm_s + params_.sigma_velocity_mm_s * nvx : 0.0;
      r.vy_mm_s = params_.velocity ? s.vy_mm_s + params_.sigma_velocity_mm_s * nvy : 0.0;
    }
    if (!queue_.push(m)) ++stats_.dropped;
  }
  if (!queue_.pop_due(now_s, params_.latency_s, out)) return false;
  ++stats_.delivered;
  return true;
}

}  // namespace nav::sensing
