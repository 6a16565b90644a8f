#include "nav/estimate/pose_filter.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "nav/geometry/kinematics.hpp"

namespace nav::estimate {

const char* to_string(MeasurementVerdict verdict) {
  switch (verdict) {
    case MeasurementVerdict::accepted:
      return "accepted";
    case MeasurementVerdict::rejected_gate:
      return "rejected_gate";
    case MeasurementVerdict::rejected_too_old:
      return "rejected_too_old";
    case MeasurementVerdict::rejected_invalid:
      return "rejected_invalid";
  }
  return "?";
}

const char* to_string(LocalisationStatus status) {
  switch (status) {
    case LocalisationStatus::localised:
      return "localised";
    case LocalisationStatus::dead_reckoning:
      return "dead_reckoning";
  }
  return "?";
}

double chi_square_quantile(int dof, double probability) {
  if (!(probability > 0.0 && probability < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  if (dof == 2) return -2.0 * std::log1p(-probability);  // CDF 1 - exp(-x/2)
  if (dof != 3) return std::numeric_limits<double>::quiet_NaN();
  // CDF of χ²(3): erf(√(x/2)) − √(2x/π)·exp(−x/2), increasing: bisection to full precision.
  const auto cdf = [](double x) {
    return std::erf(std::sqrt(0.5 * x)) -
           std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-0.5 * x);
  };
  double lo = 0.0, hi = 200.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

using geometry::wrap_angle;

bool finite(const OdometryIncrement& i) {
  return std::isfinite(i.t_s) && std::isfinite(i.left_mm) && std::isfinite(i.right_mm);
}

bool valid(const PoseMeasurement& m) {
  if (!std::isfinite(m.t_s) || !std::isfinite(m.x_mm) || !std::isfinite(m.y_mm)) return false;
  if (!(m.sigma_xy_mm > 0.0) || !std::isfinite(m.sigma_xy_mm)) return false;
  if (m.has_theta) {
    if (!std::isfinite(m.theta_rad)) return false;
    if (!(m.sigma_theta_rad > 0.0) || !std::isfinite(m.sigma_theta_rad)) return false;
  }
  return true;
}

/// The Kalman update with the first N state components measured directly (x, y[, θ]).
/// False (and nothing changed) when the gate rejects it or S is not positive definite.
template <int N>
bool update(geometry::Pose& pose, Eigen::Matrix3d& cov, const PoseMeasurement& m, double gate) {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  VecN nu;
  MatN r = MatN::Zero();
  nu(0) = m.x_mm - pose.x_mm;
  nu(1) = m.y_mm - pose.y_mm;
  r(0, 0) = r(1, 1) = m.sigma_xy_mm * m.sigma_xy_mm;
  if constexpr (N == 3) {
    nu(2) = wrap_angle(m.theta_rad - pose.theta_rad);
    r(2, 2) = m.sigma_theta_rad * m.sigma_theta_rad;
  }
  const MatN s = cov.template topLeftCorner<N, N>() + r;
  const Eigen::LLT<MatN> llt(s);
  if (llt.info() != Eigen::Success) return false;
  const VecN s_inv_nu = llt.solve(nu);
  const double d2 = nu.dot(s_inv_nu);
  if (!(d2 <= gate)) return false;
  // K = P Hᵀ S⁻¹, with H = [I_N 0].
  const Eigen::Matrix<double, 3, N> pht = cov.template leftCols<N>();
  const Eigen::Matrix<double, 3, N> k = llt.solve(pht.transpose()).transpose();
  const Eigen::Vector3d dx = k * nu;
  pose.x_mm += dx(0);
  pose.y_mm += dx(1);
  pose.theta_rad = wrap_angle(pose.theta_rad + dx(2));
  // Joseph form: stays symmetric positive semi-definite under rounding.
  Eigen::Matrix3d ikh = Eigen::Matrix3d::Identity();
  ikh.template leftCols<N>() -= k;
  Eigen::Matrix3d p = ikh * cov * ikh.transpose() + k * r * k.transpose();
  cov = 0.5 * (p + p.transpose());
  return true;
}

}  // namespace

PoseFilter::PoseFilter(const PoseFilterParams& params, const geometry::Pose& start,
                       double t_s) noexcept
    : params_(params) {
  gate2_ = chi_square_quantile(2, params.gate_probability);
  gate3_ = chi_square_quantile(3, params.gate_probability);
  reset(start, t_s);
}

void PoseFilter::reset(const geometry::Pose& start, double t_s) noexcept {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = c(1, 1) = params_.initial_sigma_xy_mm * params_.initial_sigma_xy_mm;
  c(2, 2) = params_.initial_sigma_theta_rad * params_.initial_sigma_theta_rad;
  reset(start, c, t_s);
}

void PoseFilter::reset(const geometry::Pose& start, const Eigen::Matrix3d& covariance,
                       double t_s) noexcept {
  pose_ = start;
  pose_.theta_rad = wrap_angle(start.theta_rad);
  cov_ = covariance;
  t_s_ = t_s;
  last_odometry_t_s_ = t_s;
  consumed_ = 0.0;
  ever_accepted_ = false;
  last_accept_s_ = t_s;
  head_ = count_ = 0;
  base_ = current();
}

PoseFilter::State PoseFilter::current() const noexcept {
  State s;
  s.pose = pose_;
  s.cov = cov_;
  s.t_s = t_s_;
  s.consumed = consumed_;
  s.last_accept_s = last_accept_s_;
  s.ever_accepted = ever_accepted_;
  return s;
}

void PoseFilter::load(const State& s) noexcept {
  pose_ = s.pose;
  cov_ = s.cov;
  t_s_ = s.t_s;
  consumed_ = s.consumed;
  last_accept_s_ = s.last_accept_s;
  ever_accepted_ = s.ever_accepted;
}

void PoseFilter::apply_odometry(State& s, const OdometryIncrement& inc,
                                double fraction) const noexcept {
  const double dl = fraction * inc.left_mm, dr = fraction * inc.right_mm;
  const double b = params_.wheel_base_mm;
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / b;
  // The pose moves by the odometry's exact arc (geometry::advance_arc, exact for constant wheel
  // speeds, so two fractions of one increment compose into the whole); its Jacobians need the
  // same chord and mean heading.
  const double mid = s.pose.theta_rad + 0.5 * dth;
  const double chord = std::abs(dth) > 1e-12 ? ds * std::sin(0.5 * dth) / (0.5 * dth) : ds;
  const double c = std::cos(mid), sn = std::sin(mid);
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 2) = -chord * sn;
  f(1, 2) = chord * c;
  // Jacobian with respect to the wheel travels (chord ≈ ds: the noise is small).
  Eigen::Matrix<double, 3, 2> g;
  g(0, 0) = 0.5 * c + ds * sn / (2.0 * b);
  g(0, 1) = 0.5 * c - ds * sn / (2.0 * b);
  g(1, 0) = 0.5 * sn - ds * c / (2.0 * b);
  g(1, 1) = 0.5 * sn + ds * c / (2.0 * b);
  g(2, 0) = -1.0 / b;
  g(2, 1) = 1.0 / b;
  const Eigen::Vector2d wheel_var(params_.wheel_variance_mm2_per_mm * std::abs(dl),
                                  params_.wheel_variance_mm2_per_mm * std::abs(dr));
  Eigen::Matrix3d p = f * s.cov * f.transpose() + g * wheel_var.asDiagonal() * g.transpose();
  p(2, 2) += params_.turn_variance_rad2_per_rad * std::abs(dth);
  s.cov = 0.5 * (p + p.transpose());
  s.pose = geometry::advance_arc(s.pose, ds, dth);  // the odometry's pose step
}

bool PoseFilter::apply_measurement(State& s, const PoseMeasurement& m) const noexcept {
  const bool ok =
      m.has_theta ? update<3>(s.pose, s.cov, m, gate3_) : update<2>(s.pose, s.cov, m, gate2_);
  if (ok) {
    s.last_accept_s = s.ever_accepted ? std::max(s.last_accept_s, m.t_s) : m.t_s;
    s.ever_accepted = true;
  }
  return ok;
}

void PoseFilter::apply_entry(State& s, std::size_t index) noexcept {
  Entry& e = at(index);
  if (!e.is_measurement) {
    apply_odometry(s, e.odometry, 1.0 - s.consumed);
    s.consumed = 0.0;
    s.t_s = e.odometry.t_s;
    return;
  }
  // Inside the next odometry increment: advance the state by the part of it before the
  // measurement, the rest follows with the increment itself.
  for (std::size_t k = index + 1; k < count_; ++k) {
    const Entry& next = at(k);
    if (next.is_measurement) continue;
    const double span = next.odometry.t_s - s.t_s;
    const double f = span > 0.0 ? std::clamp((e.measurement.t_s - s.t_s) / span, 0.0, 1.0) : 0.0;
    if (f > s.consumed) {
      apply_odometry(s, next.odometry, f - s.consumed);
      s.consumed = f;
    }
    break;
  }
  e.accepted = apply_measurement(s, e.measurement);
}

void PoseFilter::push_back(const Entry& e) noexcept {
  if (count_ == kHistory) {
    base_ = at(0).after;
    head_ = (head_ + 1) % kHistory;
    --count_;
  }
  at(count_) = e;
  ++count_;
}

void PoseFilter::predict(const OdometryIncrement& increment) noexcept {
  if (!finite(increment)) {
    ++counters_.rejected_invalid;
    return;
  }
  ++counters_.predictions;
  Entry e;
  e.odometry = increment;
  e.odometry.t_s = std::max(increment.t_s, last_odometry_t_s_);
  last_odometry_t_s_ = e.odometry.t_s;
  // Measurements newer than the previous odometry sit at the ring's end, applied to the
  // estimate as it was. Those before this increment's time fall inside it: re-apply them with
  // their fraction of it (what a replay does); those after it stay after it.
  std::size_t trailing = count_;
  while (trailing > 0 && at(trailing - 1).is_measurement) --trailing;
  std::size_t pos = count_;
  while (pos > trailing && at(pos - 1).measurement.t_s > e.odometry.t_s) --pos;
  if (trailing == count_) {
    State s = current();
    apply_odometry(s, e.odometry, 1.0 - s.consumed);
    s.consumed = 0.0;
    s.t_s = e.odometry.t_s;
    e.after = s;
    push_back(e);
    load(s);
    return;
  }
  if (count_ == kHistory) {  // drop the oldest entry to make room
    base_ = at(0).after;
    head_ = (head_ + 1) % kHistory;
    --count_;
    if (trailing > 0) --trailing;
    --pos;
  }
  for (std::size_t j = count_; j > pos; --j) at(j) = at(j - 1);
  at(pos) = e;
  ++count_;
  State s = state_before(trailing);
  for (std::size_t j = trailing; j < count_; ++j) {
    Entry& r = at(j);
    const bool was = r.accepted;
    apply_entry(s, j);
    if (r.is_measurement && r.accepted != was) note_verdict_change(r.accepted);
    r.after = s;
  }
  load(s);
}

void PoseFilter::note_verdict_change(bool now_accepted) noexcept {
  ++counters_.verdict_changes;
  if (now_accepted) {
    ++counters_.accepted;
    if (counters_.rejected_gate > 0) --counters_.rejected_gate;
  } else {
    ++counters_.rejected_gate;
    if (counters_.accepted > 0) --counters_.accepted;
  }
}

MeasurementVerdict PoseFilter::correct(const PoseMeasurement& m) noexcept {
  if (!valid(m)) {
    ++counters_.rejected_invalid;
    return MeasurementVerdict::rejected_invalid;
  }
  if (m.t_s < last_odometry_t_s_ - params_.max_delay_s) {
    ++counters_.rejected_too_old;
    return MeasurementVerdict::rejected_too_old;
  }
  // Insertion point: after every entry at or before the measurement's time.
  std::size_t pos = count_;
  const auto time_of = [&](std::size_t i) {
    const Entry& e = at(i);
    return e.is_measurement ? e.measurement.t_s : e.odometry.t_s;
  };
  while (pos > 0 && time_of(pos - 1) > m.t_s) --pos;
  // A full ring drops its oldest entry: the measurement must still be after the new base.
  if (count_ == kHistory) {
    if (pos == 0 || m.t_s < at(0).after.t_s) {
      ++counters_.rejected_too_old;
      return MeasurementVerdict::rejected_too_old;
    }
    base_ = at(0).after;
    head_ = (head_ + 1) % kHistory;
    --count_;
    --pos;
  } else if (pos == 0 && m.t_s < base_.t_s) {
    ++counters_.rejected_too_old;
    return MeasurementVerdict::rejected_too_old;
  }
  Entry e;
  e.is_measurement = true;
  e.measurement = m;
  for (std::size_t j = count_; j > pos; --j) at(j) = at(j - 1);
  at(pos) = e;
  ++count_;
  if (pos + 1 < count_) {
    ++counters_.replays;
    counters_.replayed_steps += count_ - pos - 1;
  }
  State s = state_before(pos);
  bool fresh_accepted = false;
  for (std::size_t j = pos; j < count_; ++j) {
    Entry& r = at(j);
    const bool was = r.accepted;
    apply_entry(s, j);
    if (j == pos) {
      fresh_accepted = r.accepted;
    } else if (r.is_measurement && r.accepted != was) {
      note_verdict_change(r.accepted);
    }
    r.after = s;
  }
  load(s);
  if (fresh_accepted) {
    rejected_in_a_row_ = 0;
    ++counters_.accepted;
    return MeasurementVerdict::accepted;
  }
  if (relocalise(m, at(pos).after)) return MeasurementVerdict::accepted;
  ++counters_.rejected_gate;
  return MeasurementVerdict::rejected_gate;
}

bool PoseFilter::relocalise(const PoseMeasurement& m, const State& at_m) noexcept {
  if (params_.relocalise_after <= 0) return false;
  constexpr double kAgreeSlack_mm = 10.0;
  const geometry::Vec2 innovation{m.x_mm - at_m.pose.x_mm, m.y_mm - at_m.pose.y_mm};
  const bool agrees =
      rejected_in_a_row_ > 0 && geometry::norm(innovation - last_innovation_) <=
                                    3.0 * std::sqrt(2.0) * m.sigma_xy_mm + kAgreeSlack_mm;
  rejected_in_a_row_ = agrees ? rejected_in_a_row_ + 1 : 1;
  last_innovation_ = innovation;
  if (rejected_in_a_row_ < params_.relocalise_after) return false;
  // Moved by the innovation (the odometry since the measurement's time is kept), the
  // position's σ the measurement's, the heading's as it was unless measured too.
  geometry::Pose p = pose_;
  p.x_mm += innovation.x;
  p.y_mm += innovation.y;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = c(1, 1) = m.sigma_xy_mm * m.sigma_xy_mm;
  c(2, 2) = cov_(2, 2);
  if (m.has_theta) {
    p.theta_rad += wrap_angle(m.theta_rad - at_m.pose.theta_rad);
    c(2, 2) = m.sigma_theta_rad * m.sigma_theta_rad;
  }
  const double odometry_t = last_odometry_t_s_;  // reset() would move it to the state's time
  reset(p, c, t_s_);
  last_odometry_t_s_ = odometry_t;
  ever_accepted_ = true;
  last_accept_s_ = m.t_s;
  base_ = current();
  rejected_in_a_row_ = 0;
  ++counters_.relocalised;
  ++counters_.accepted;
  return true;
}

PoseEstimate PoseFilter::estimate() const noexcept {
  PoseEstimate out;
  out.t_s = t_s_;
  out.pose = pose_;
  out.covariance = cov_;
  out.sigma_x_mm = std::sqrt(std::max(0.0, cov_(0, 0)));
  out.sigma_y_mm = std::sqrt(std::max(0.0, cov_(1, 1)));
  out.sigma_theta_rad = std::sqrt(std::max(0.0, cov_(2, 2)));
  // Largest eigenvalue of the symmetric 2×2 position block, in closed form.
  const double a = cov_(0, 0), d = cov_(1, 1), b = cov_(0, 1);
  const double half_trace = 0.5 * (a + d);
  const double root = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
  out.sigma_position_mm = std::sqrt(std::max(0.0, half_trace + root));
  out.since_measurement_s = ever_accepted_ ? std::max(0.0, t_s_ - last_accept_s_)
                                           : std::numeric_limits<double>::infinity();
  out.status = ever_accepted_ && out.since_measurement_s <= params_.localised_timeout_s
                   ? LocalisationStatus::localised
                   : LocalisationStatus::dead_reckoning;
  return out;
}

}  // namespace nav::estimate
