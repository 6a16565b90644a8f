#pragma once
// Other robots as discs moving at constant velocity in the collision check (docs/collision.md,
// "Moving discs"). The robot follows a Motion at a known progress-time law (constant wheel
// speeds, optionally braking), so where it is at each time is known. The horizon is split into
// K time slices; in each, the disc is replaced by the capsule it sweeps during the slice (as a
// circumscribed convex polygon) and the robot's motion over that slice is checked against the
// capsules with the three-step check (free_distance_along). Conservative: the disc is inside
// its capsule for the whole slice, so a contact the disc makes is found at or before its
// progress; the price is false alarms when the robot passes where the disc was or will be
// within the same slice (smaller with more slices).
//
// A disc standing still is its circumscribed polygon over the whole horizon, as opponents are
// given to free_distance_along today (MovingObstacle), and gives the same answer.
// No allocation per query (fixed-size arrays), never throws.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/collision/world.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::collision {

struct MovingDisc {
  geometry::Vec2 center_mm;      ///< at time 0 (the motion's start)
  double radius_mm = 0.0;        ///< grown by the track's uncertainty as the caller wishes
  geometry::Vec2 velocity_mm_s;  ///< constant over the horizon, or until moving_for_s
  /// How long the disc moves (s); it stands where it got to after that. Infinite: the whole
  /// horizon. A hypothesis held only until the tracker would tell (a robot turning round).
  double moving_for_s = std::numeric_limits<double>::infinity();
  /// Where the disc is at time t (s).
  geometry::Vec2 at(double t_s) const {
    return center_mm + velocity_mm_s * std::min(t_s, moving_for_s);
  }
  /// The same disc turned round now: its velocity reversed, moving for for_s, standing after.
  MovingDisc turned_round(double for_s) const {
    MovingDisc d = *this;
    d.velocity_mm_s = velocity_mm_s * -1.0;
    d.moving_for_s = for_s;
    return d;
  }
};

/// How long nav-run checks a moving tracked robot turned round (MovingDisc::turned_round):
/// as long as the tracker takes to see a turn (0.3-0.5 s in the soak); beyond that the tracked
/// velocity says where it goes, and a disc followed back over the whole dwell would close for
/// good a passage a robot patrols (docs/sensing.md). nav-bench's --robots checks the same.
inline constexpr double kTurnedRoundFor_s = 0.5;

/// How the robot moves along the motion in time: progress(t) = speed·t − deceleration·t²/2
/// until it stops (deceleration 0: constant speed), capped at the query's max_progress.
/// Progress units as Motion's: mm of fulcrum travel, rad when turning in place.
struct MotionTiming {
  double speed = 0.0;         ///< progress per second at time 0 (>= 0)
  double deceleration = 0.0;  ///< progress per s² (>= 0)
  /// How long the discs are followed (s). 0: until the robot reaches max_progress (constant
  /// speed) or stops (braking). A robot that stops before the horizon ends stays checked
  /// where it stopped: a disc coming at it there is a contact at that progress.
  double horizon_s = 0.0;
  /// (Inline: the controller's circle test asks it at 9 instants per sample.)
  double progress_at(double t_s, double max_progress) const {
    double p = 0.0;
    if (deceleration > 0.0) {
      const double t = std::min(t_s, speed / deceleration);
      p = speed * t - 0.5 * deceleration * t * t;
    } else {
      p = speed * t_s;
    }
    return std::clamp(p, 0.0, max_progress);
  }
};

struct MovingDiscOptions {
  int time_slices = 8;     ///< K (1..kMaxSlices); more: fewer false alarms, more time
  int polygon_sides = 16;  ///< of each circumscribed circle (4..kMaxSides): 2 % larger at 16
};

/// The regular polygon with `sides` vertices circumscribing the disc, counter-clockwise
/// (out.size() >= sides; returns sides, or 0 when out is too small or sides < 3).
int disc_polygon(geometry::Vec2 center_mm, double radius_mm, int sides,
                 std::span<geometry::Vec2> out);
/// A convex counter-clockwise polygon containing the capsule swept by the disc from a to b:
/// the hull of the circumscribed polygons at both ends (out.size() >= 2·sides; returns its
/// vertex count, 0 when out is too small).
int capsule_polygon(geometry::Vec2 a_mm, geometry::Vec2 b_mm, double radius_mm, int sides,
                    std::span<geometry::Vec2> out);

class MovingDiscCheck {
 public:
  static constexpr int kMaxDiscs = 8;
  static constexpr int kMaxSlices = 64;
  static constexpr int kMaxSides = 32;

  /// Keeps the world's robot shape (an obstacle-free copy: the discs are the only obstacles
  /// here). Allocates once, here.
  explicit MovingDiscCheck(const CollisionWorld& world);

  /// Free progress along `motion` up to max_progress against the discs (at most kMaxDiscs are
  /// looked at). Result as free_distance_along's, with contact.moving_obstacle the disc's
  /// index (the contact point lies on the slice's capsule, not on the disc). A stationary
  /// motion (or one the timing never moves) is checked where it stands: stationary when no
  /// disc reaches it within the horizon, else contact at progress 0. invalid_motion for
  /// non-finite input, a negative speed, deceleration or maximum, or no horizon at all.
  CollisionResult free_distance(const Motion& motion, double max_progress,
                                const MotionTiming& timing, std::span<const MovingDisc> discs,
                                const MovingDiscOptions& options = {}) const noexcept;

  const CollisionWorld& robot_world() const noexcept { return robot_; }

 private:
  CollisionWorld robot_;
};

/// The static world and the moving discs together: free_distance_along(world, motion,
/// max_progress, options), then the discs up to its contact; the disc answer when a disc
/// stops the robot first (or the static one is free and the timing's reach is shorter), else
/// the static answer.
CollisionResult free_distance_with_discs(const CollisionWorld& world, const MovingDiscCheck& check,
                                         const Motion& motion, double max_progress,
                                         const MotionTiming& timing,
                                         std::span<const MovingDisc> discs,
                                         const QueryOptions& options = {},
                                         const MovingDiscOptions& disc_options = {});

}  // namespace nav::collision
