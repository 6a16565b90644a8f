#include "nav/collision/moving_discs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace nav::collision {

using geometry::Vec2;

int disc_polygon(Vec2 c, double r, int sides, std::span<Vec2> out) {
  if (sides < 3 || out.size() < static_cast<std::size_t>(sides)) return 0;
  // Circumscribed: the edges' midpoints (the closest points to the centre) at distance r.
  const double big = r / std::cos(std::numbers::pi / sides);
  for (int i = 0; i < sides; ++i) {
    const double a = 2.0 * std::numbers::pi * i / sides;
    out[static_cast<std::size_t>(i)] = {c.x + big * std::cos(a), c.y + big * std::sin(a)};
  }
  return sides;
}

int capsule_polygon(Vec2 a, Vec2 b, double r, int sides, std::span<Vec2> out) {
  if (sides < 3 || sides > MovingDiscCheck::kMaxSides ||
      out.size() < 2 * static_cast<std::size_t>(sides)) {
    return 0;
  }
  const Vec2 u = b - a;
  if (u.x == 0.0 && u.y == 0.0) return disc_polygon(a, r, sides, out);
  // The hull of the circumscribed polygons at a and b is the polygon swept along a -> b:
  // the vertices of its edges facing +u moved to b, then those of the edges facing -u at a,
  // counter-clockwise; the two vertices where the arcs meet are in both (the long edges).
  // n + 2 vertices, no sort, no hull search.
  std::array<Vec2, MovingDiscCheck::kMaxSides> v;
  std::array<bool, MovingDiscCheck::kMaxSides> faces_u;  // edge i: vertex i -> i + 1
  disc_polygon({0.0, 0.0}, r, sides, v);
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * std::numbers::pi * (i + 0.5) / sides;  // edge i's normal
    faces_u[i] = std::cos(angle) * u.x + std::sin(angle) * u.y >= 0.0;
  }
  int first = 0;  // first +u edge after a -u one
  while (first < sides && !(faces_u[first] && !faces_u[(first + sides - 1) % sides])) ++first;
  if (first == sides) {
    // Every edge faces +u: u is so short that the products underflow. One polygon around
    // both ends instead (conservative).
    return disc_polygon(a + u * 0.5, r + norm(u), sides, out);
  }
  int k = 0, i = first;
  out[k++] = b + v[i];
  while (faces_u[i] && k <= sides) {  // the +u edges' far vertices, at b
    i = (i + 1) % sides;
    out[k++] = b + v[i];
  }
  out[k++] = a + v[i];
  while (i != first) {  // the -u edges' far vertices, at a
    i = (i + 1) % sides;
    out[k++] = a + v[i];
  }
  return k;
}

MovingDiscCheck::MovingDiscCheck(const CollisionWorld& world) {
  robot_.shape = world.shape;
  robot_.robot = world.robot;
  robot_.robot_radius_mm = world.robot_radius_mm;
}

namespace {

bool finite_pose(const geometry::Pose& p) {
  return std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad);
}

CollisionResult invalid() {
  CollisionResult r;
  r.status = CollisionStatus::invalid_motion;
  return r;
}

void set_progress(CollisionResult& r, const Motion& motion, double progress) {
  r.progress = progress;
  r.travel_mm = travel_mm(motion, progress);
  r.turn_rad = std::abs(heading_change_rad(motion, progress));
}

}  // namespace

CollisionResult MovingDiscCheck::free_distance(const Motion& motion, double max_progress,
                                               const MotionTiming& timing,
                                               std::span<const MovingDisc> discs,
                                               const MovingDiscOptions& options) const noexcept {
  if (!finite_pose(motion.start) || !std::isfinite(motion.curvature_per_mm) ||
      !(max_progress >= 0.0) || !std::isfinite(max_progress) || !(timing.speed >= 0.0) ||
      !std::isfinite(timing.speed) || !(timing.deceleration >= 0.0) ||
      !std::isfinite(timing.deceleration) || !(timing.horizon_s >= 0.0) ||
      !std::isfinite(timing.horizon_s)) {
    return invalid();
  }
  const std::size_t n = std::min<std::size_t>(discs.size(), kMaxDiscs);
  for (std::size_t j = 0; j < n; ++j) {
    const MovingDisc& d = discs[j];
    if (!std::isfinite(d.center_mm.x) || !std::isfinite(d.center_mm.y) ||
        !std::isfinite(d.radius_mm) || !std::isfinite(d.velocity_mm_s.x) ||
        !std::isfinite(d.velocity_mm_s.y) || !(d.moving_for_s >= 0.0)) {
      return invalid();
    }
  }
  const bool moves =
      motion.kind != Motion::Kind::stationary && timing.speed > 0.0 && max_progress > 0.0;
  // The horizon: given, or until the robot reaches max_progress or stops.
  double horizon = timing.horizon_s;
  if (horizon <= 0.0 && moves) {
    if (timing.deceleration > 0.0) {
      const double v = timing.speed, a = timing.deceleration;
      const double disc = v * v - 2.0 * a * max_progress;
      horizon = disc > 0.0 ? (v - std::sqrt(disc)) / a : v / a;
    } else {
      horizon = max_progress / timing.speed;
    }
  }
  if (!(horizon > 0.0) || !std::isfinite(horizon)) return invalid();

  CollisionResult result;
  result.status = moves ? CollisionStatus::free : CollisionStatus::stationary;
  const double reach = moves ? timing.progress_at(horizon, max_progress) : 0.0;
  set_progress(result, motion, reach);

  const int slices = std::clamp(options.time_slices, 1, kMaxSlices);
  const int sides = std::clamp(options.polygon_sides, 4, kMaxSides);
  std::array<Vec2, kMaxDiscs * 2 * kMaxSides> storage;
  std::array<MovingObstacle, kMaxDiscs> obstacles;
  std::array<int, kMaxDiscs> index{};  // obstacle -> disc
  bool all_static = true;
  for (std::size_t j = 0; j < n; ++j) {
    all_static = all_static && discs[j].velocity_mm_s.x == 0.0 && discs[j].velocity_mm_s.y == 0.0;
  }
  // The polygons' reach beyond the disc, for the relevance test below.
  const double poly_scale = 1.0 / std::cos(std::numbers::pi / sides);
  // The discs that can reach the robot in [t0, t1] (all when fulcrum_reach < 0): the robot
  // stays within its radius of a fulcrum that stays within fulcrum_reach of `fulcrum`.
  const auto build = [&](double t0, double t1, Vec2 fulcrum, double fulcrum_reach) {
    std::size_t count = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const MovingDisc& d = discs[j];
      if (!(d.radius_mm > 0.0)) continue;
      if (fulcrum_reach >= 0.0) {
        const Vec2 a = d.at(t0), ab = d.at(t1) - a;
        const double l2 = norm2(ab);
        const double t = l2 > 0.0 ? std::clamp(dot(fulcrum - a, ab) / l2, 0.0, 1.0) : 0.0;
        const double gap = norm(a + ab * t - fulcrum);
        if (gap > d.radius_mm * poly_scale + robot_.robot_radius_mm + fulcrum_reach + 1.0) {
          continue;
        }
      }
      const std::span<Vec2> out(storage.data() + count * 2 * kMaxSides, 2 * kMaxSides);
      const Vec2 a = d.at(t0), b = d.at(t1);
      const int k = a == b ? disc_polygon(a, d.radius_mm, sides, out)
                           : capsule_polygon(a, b, d.radius_mm, sides, out);
      obstacles[count] = MovingObstacle{out.first(static_cast<std::size_t>(k))};
      index[count] = static_cast<int>(j);
      ++count;
    }
    return count;
  };
  const auto contact_at = [&](double progress, const Contact& c) {
    CollisionResult r;
    r.status = CollisionStatus::contact;
    set_progress(r, motion, progress);
    r.contact = c;
    if (c.moving_obstacle >= 0) r.contact.moving_obstacle = index[c.moving_obstacle];
    return r;
  };
  // Which obstacle the robot touches standing at `pose` (-1: none).
  const auto touching = [&](const geometry::Pose& pose, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) {
      if (footprint_touches(robot_, pose, std::span<const MovingObstacle>(&obstacles[k], 1))) {
        return static_cast<int>(k);
      }
    }
    return -1;
  };

  if (all_static && moves) {
    // Standing discs: their polygons over the whole motion, as today's MovingObstacle check.
    const std::size_t count = build(0.0, 0.0, {}, -1.0);
    QueryOptions q;
    q.moving = std::span<const MovingObstacle>(obstacles.data(), count);
    CollisionResult r = free_distance_along(robot_, motion, reach, q);
    if (r.contact.moving_obstacle >= 0)
      r.contact.moving_obstacle = index[r.contact.moving_obstacle];
    return r;
  }

  // Coarse pass: the whole motion against the whole sweep of every disc. Free there is free in
  // every slice (each slice's capsule lies inside the whole one); otherwise refine by slices.
  if (moves && slices > 1) {
    const std::size_t count = build(0.0, horizon, motion.start.position(),
                                    motion.kind == Motion::Kind::turn_in_place ? 0.0 : reach);
    if (count == 0) return result;
    QueryOptions q;
    q.moving = std::span<const MovingObstacle>(obstacles.data(), count);
    const CollisionResult r = free_distance_along(robot_, motion, reach, q);
    if (r.status == CollisionStatus::free && !r.start_overlap) return result;
  }
  const Vec2 heading{std::cos(motion.start.theta_rad), std::sin(motion.start.theta_rad)};
  for (int i = 0; i < slices; ++i) {
    const double t0 = horizon * i / slices, t1 = horizon * (i + 1) / slices;
    const double p0 = moves ? timing.progress_at(t0, max_progress) : 0.0;
    const double p1 = moves ? timing.progress_at(t1, max_progress) : 0.0;
    const geometry::Pose start = pose_after(motion, p0, heading);
    const double travel = motion.kind == Motion::Kind::turn_in_place ? 0.0 : p1 - p0;
    const std::size_t count = build(t0, t1, start.position(), travel);
    if (count == 0) continue;
    if (p1 > p0) {
      Motion m = motion;
      m.start = start;
      QueryOptions q;
      q.moving = std::span<const MovingObstacle>(obstacles.data(), count);
      const CollisionResult r = free_distance_along(robot_, m, p1 - p0, q);
      if (r.status == CollisionStatus::invalid_motion) return r;
      if (r.start_overlap || r.status == CollisionStatus::already_overlapping) {
        // Already inside this slice's capsule: blocked from here on (conservative).
        Contact c;
        c.moving_obstacle = touching(start, count);
        c.point_mm = start.position();
        return contact_at(p0, c);
      }
      if (r.status == CollisionStatus::contact) return contact_at(p0 + r.progress, r.contact);
    } else {
      const int k = touching(start, count);
      if (k >= 0) {
        Contact c;
        c.moving_obstacle = k;
        c.point_mm = start.position();
        return contact_at(p0, c);
      }
    }
  }
  return result;
}

CollisionResult free_distance_with_discs(const CollisionWorld& world, const MovingDiscCheck& check,
                                         const Motion& motion, double max_progress,
                                         const MotionTiming& timing,
                                         std::span<const MovingDisc> discs,
                                         const QueryOptions& options,
                                         const MovingDiscOptions& disc_options) {
  const CollisionResult s = free_distance_along(world, motion, max_progress, options);
  if (s.status == CollisionStatus::invalid_motion || discs.empty()) return s;
  // Beyond a static contact nothing matters: the discs are checked up to it.
  const bool stopped = s.status == CollisionStatus::contact;
  const CollisionResult d =
      check.free_distance(motion, stopped ? s.progress : max_progress, timing, discs, disc_options);
  if (d.status == CollisionStatus::invalid_motion) return d;
  const auto blocked = [](const CollisionResult& r) {
    return r.status == CollisionStatus::contact || r.status == CollisionStatus::already_overlapping;
  };
  if (blocked(d) && (!blocked(s) || d.progress < s.progress)) return d;
  // Free of discs only as far as the timing takes the robot within the horizon.
  if (!blocked(s) && d.progress < s.progress) return d;
  return s;
}

}  // namespace nav::collision
