#include "nav/estimate/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace nav::estimate {

namespace {

bool valid(const Detection& d) {
  if (!std::isfinite(d.x_mm) || !std::isfinite(d.y_mm) || !std::isfinite(d.radius_mm)) {
    return false;
  }
  if (!(d.radius_mm > 0.0)) return false;
  return !d.has_velocity || (std::isfinite(d.vx_mm_s) && std::isfinite(d.vy_mm_s));
}

/// √ of the largest eigenvalue of a symmetric 2×2 block.
double max_sigma(double a, double b, double d) {
  const double root = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
  return std::sqrt(std::max(0.0, 0.5 * (a + d) + root));
}

}  // namespace

std::size_t Tracker::size() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.live; }));
}

void Tracker::clear() noexcept {
  for (Track& t : tracks_) t.live = false;
}

void Tracker::propagate(const Track& track, double dt, Eigen::Vector4d& x,
                        Eigen::Matrix4d& p) const noexcept {
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  x = f * track.x;
  // Piecewise-constant white acceleration over dt, each axis independent.
  const double q = params_.sigma_acceleration_mm_s2 * params_.sigma_acceleration_mm_s2;
  const double dt2 = dt * dt;
  Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
  qm(0, 0) = qm(1, 1) = 0.25 * dt2 * dt2 * q;
  qm(0, 2) = qm(2, 0) = qm(1, 3) = qm(3, 1) = 0.5 * dt2 * dt * q;
  qm(2, 2) = qm(3, 3) = dt2 * q;
  p = f * track.p * f.transpose() + qm;
}

double Tracker::gate_distance2(const Track& track, double t_s, const Detection& d) const noexcept {
  Eigen::Vector4d x;
  Eigen::Matrix4d p;
  propagate(track, std::max(0.0, t_s - track.t_s), x, p);
  const double dx = d.x_mm - x(0), dy = d.y_mm - x(1);
  const double gate = params_.gate_mm + params_.sigma_k * max_sigma(p(0, 0), p(0, 1), p(1, 1));
  const double d2 = dx * dx + dy * dy;
  return d2 <= gate * gate ? d2 : -1.0;
}

void Tracker::start(double t_s, const Detection& d) noexcept {
  Track* slot = nullptr;
  for (Track& t : tracks_) {
    if (!t.live) {
      slot = &t;
      break;
    }
  }
  if (slot == nullptr) {  // replace the longest-unseen track if it is stale
    Track* oldest = &tracks_[0];
    for (Track& t : tracks_) {
      if (t.t_s < oldest->t_s) oldest = &t;
    }
    if (t_s - oldest->t_s > params_.stale_s) slot = oldest;
  }
  if (slot == nullptr) {
    ++counters_.ignored_full;
    return;
  }
  ++counters_.started;
  Track& t = *slot;
  t = Track{};
  t.live = true;
  t.track_id = next_id_++;
  t.detector_id = d.id;
  t.t_s = t.first_s = t_s;
  t.radius_mm = d.radius_mm;
  t.updates = 1;
  const double sp = params_.sigma_position_mm;
  const double sv =
      d.has_velocity ? params_.sigma_velocity_mm_s : params_.initial_sigma_velocity_mm_s;
  t.x << d.x_mm, d.y_mm, d.has_velocity ? d.vx_mm_s : 0.0, d.has_velocity ? d.vy_mm_s : 0.0;
  t.p.diagonal() << sp * sp, sp * sp, sv * sv, sv * sv;
}

void Tracker::correct(Track& t, double t_s, const Detection& d) noexcept {
  Eigen::Vector4d x;
  Eigen::Matrix4d p;
  propagate(t, t_s - t.t_s, x, p);
  const double rp = params_.sigma_position_mm * params_.sigma_position_mm;
  if (params_.manoeuvre_chi2 > 0.0) {
    // The position innovation against its covariance: far outside, the constant-velocity model
    // no longer holds (a robot turning round at the end of its way); let the velocity go.
    const Eigen::Vector2d nu(d.x_mm - x(0), d.y_mm - x(1));
    const Eigen::Matrix2d sp = p.topLeftCorner<2, 2>() + Eigen::Matrix2d::Identity() * rp;
    const Eigen::LLT<Eigen::Matrix2d> llt(sp);
    if (llt.info() == Eigen::Success && nu.dot(llt.solve(nu)) > params_.manoeuvre_chi2) {
      const double q =
          params_.manoeuvre_sigma_velocity_mm_s * params_.manoeuvre_sigma_velocity_mm_s;
      p(2, 2) += q;
      p(3, 3) += q;
      ++counters_.manoeuvres;
    }
  }
  const double rv = params_.sigma_velocity_mm_s * params_.sigma_velocity_mm_s;
  Eigen::Matrix4d ikh = Eigen::Matrix4d::Identity();
  if (d.has_velocity) {
    const Eigen::Vector4d z(d.x_mm, d.y_mm, d.vx_mm_s, d.vy_mm_s);
    Eigen::Matrix4d r = Eigen::Matrix4d::Zero();
    r.diagonal() << rp, rp, rv, rv;
    const Eigen::LLT<Eigen::Matrix4d> llt(p + r);
    if (llt.info() != Eigen::Success) return;
    const Eigen::Matrix4d k = llt.solve(p).transpose();  // P S⁻¹ (both symmetric)
    x += k * (z - x);
    ikh -= k;
    p = ikh * p * ikh.transpose() + k * r * k.transpose();
  } else {
    const Eigen::Vector2d z(d.x_mm, d.y_mm);
    const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * rp;
    const Eigen::LLT<Eigen::Matrix2d> llt(p.topLeftCorner<2, 2>() + r);
    if (llt.info() != Eigen::Success) return;
    const Eigen::Matrix<double, 4, 2> k =
        llt.solve(p.leftCols<2>().transpose()).transpose();  // P Hᵀ S⁻¹
    x += k * (z - x.head<2>());
    ikh.leftCols<2>() -= k;
    p = ikh * p * ikh.transpose() + k * r * k.transpose();
  }
  // The robots cannot go faster than their top speed: a wild early estimate is cut back.
  const double speed = std::hypot(x(2), x(3));
  if (speed > params_.max_speed_mm_s) x.tail<2>() *= params_.max_speed_mm_s / speed;
  t.x = x;
  t.p = 0.5 * (p + p.transpose());
  t.t_s = t_s;
  t.radius_mm = d.radius_mm;
  ++t.updates;
  ++counters_.associated;
}

void Tracker::update(double t_s, std::span<const Detection> detections) noexcept {
  counters_.detections += detections.size();
  if (!std::isfinite(t_s)) {
    counters_.invalid += detections.size();
    return;
  }
  if (detections.size() > kMaxDetections) {
    counters_.invalid += detections.size() - kMaxDetections;
    detections = detections.first(kMaxDetections);
  }
  std::array<bool, kMaxDetections> done{};
  std::array<bool, kMaxTracks> used{};
  const auto apply = [&](std::size_t i, std::size_t k) {
    done[i] = used[k] = true;
    if (t_s < tracks_[k].t_s) {
      ++counters_.ignored_late;
      return;
    }
    correct(tracks_[k], t_s, detections[i]);
  };
  // Invalid ones, then those with a detector id: their own track.
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    if (!valid(d)) {
      ++counters_.invalid;
      done[i] = true;
      continue;
    }
    if (d.id < 0) continue;
    for (std::size_t k = 0; k < kMaxTracks; ++k) {
      if (tracks_[k].live && !used[k] && tracks_[k].detector_id == d.id) {
        apply(i, k);
        break;
      }
    }
  }
  // Without ids: the closest gated detection-track pair first, until none is left. Tracks
  // that carry a detector id are matched by id only.
  for (;;) {
    double best = -1.0;
    std::size_t bi = 0, bk = 0;
    for (std::size_t i = 0; i < detections.size(); ++i) {
      if (done[i] || detections[i].id >= 0) continue;
      for (std::size_t k = 0; k < kMaxTracks; ++k) {
        const Track& t = tracks_[k];
        if (!t.live || used[k] || t.detector_id >= 0) continue;
        const double d2 = gate_distance2(t, t_s, detections[i]);
        if (d2 >= 0.0 && (best < 0.0 || d2 < best)) {
          best = d2;
          bi = i;
          bk = k;
        }
      }
    }
    if (best < 0.0) break;
    apply(bi, bk);
  }
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (!done[i]) start(t_s, detections[i]);
  }
}

std::span<const TrackOutput> Tracker::predict(double t_s) noexcept {
  std::size_t n = 0;
  for (Track& t : tracks_) {
    if (!t.live) continue;
    const double age = t_s - t.t_s;
    if (age > params_.drop_s) {
      t.live = false;
      ++counters_.dropped;
      continue;
    }
    const bool stale = age > params_.stale_s;
    Eigen::Vector4d x;
    Eigen::Matrix4d p;
    propagate(t, std::clamp(age, 0.0, params_.stale_s), x, p);
    TrackOutput& o = out_[n++];
    o.track_id = t.track_id;
    o.detector_id = t.detector_id;
    o.x_mm = x(0);
    o.y_mm = x(1);
    o.vx_mm_s = stale ? 0.0 : x(2);
    o.vy_mm_s = stale ? 0.0 : x(3);
    o.radius_mm = t.radius_mm;
    o.sigma_position_mm = max_sigma(p(0, 0), p(0, 1), p(1, 1));
    o.sigma_velocity_mm_s = max_sigma(p(2, 2), p(2, 3), p(3, 3));
    o.grown_radius_mm = t.radius_mm + params_.sigma_k * o.sigma_position_mm +
                        (stale ? params_.max_speed_mm_s * (age - params_.stale_s) : 0.0);
    o.age_s = age;
    o.tracked_s = t_s - t.first_s;
    o.updates = t.updates;
    o.stale = stale;
  }
  return {out_.data(), n};
}

}  // namespace nav::estimate
