#pragma once
// Can the robot stand at a pose at all? Checked once, before the robot moves (nav-run, nav-map
// path), so that a goal or start the outline cannot occupy is refused at once, naming what is
// in the way, instead of being driven at until the time limit (issue #17). The outline is the
// one the controller checks (collision::make_collision_world with the safety margin) and the
// test is the controller's own (collision::footprint_touches, free_distance_along for turns in
// place); each collision piece keeps the index of the map obstacle it was decomposed from
// (WorldPiece::obstacle), which names it.
//
// Set-up code: allocates and may throw; never called in the control cycle.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nav/collision/world.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/bundle.hpp"
#include "nav/run/mission.hpp"
#include "nav/run/params.hpp"

namespace nav::run {

/// What the outline meets at one pose. Touching counts (the collision check's convention).
struct PoseFit {
  bool off_table = false;      ///< the fulcrum lies outside the table
  bool edge = false;           ///< an outline vertex is on or beyond the table's edge
  std::vector<int> obstacles;  ///< map obstacles touched (Bundle::obstacles indices, no borders)
  bool fits() const { return !off_table && !edge && obstacles.empty(); }
};

/// The result of looking for a heading at which the outline fits at a position.
struct HeadingFit {
  bool fits_somewhere = false;
  bool fits_everywhere = false;  ///< a whole turn in place is free: any heading will do
  /// fits_somewhere && !fits_everywhere: the chosen heading (rad, in [-pi, pi]).
  double heading_rad = 0.0;
  /// The fitting headings as counter-clockwise intervals [from, to] (rad, to > from), exact at
  /// their ends (found by the turn-in-place check); empty when none or all fit.
  std::vector<std::pair<double, double>> intervals;
  /// Nothing fits: what the outline meets at the sampled headings (the union).
  PoseFit blocked;
};

/// Headings are sampled this far apart (degrees) before each fitting sample's interval is
/// measured exactly by turning in place. A window of fitting headings narrower than this that
/// holds no sample can be missed (then the goal is refused): far narrower than any heading
/// tolerance a robot can end within.
inline constexpr double kHeadingSample_deg = 1.0;

class Feasibility {
 public:
  /// world: the outline to check, built from `bundle` (both must outlive this object).
  Feasibility(const map::Bundle& bundle, const collision::CollisionWorld& world);

  /// What the outline at `pose` meets.
  PoseFit at(const geometry::Pose& pose) const;

  /// A heading at which the outline fits at `position`. When the outline fits only at some
  /// headings, the chosen one is the fitting heading nearest to `preferred_rad` (the bearing
  /// the robot arrives on), kept keep_off_rad (and 0.06 degrees more) inside the fitting
  /// interval, so that a robot ending within that heading tolerance of it still fits; or the
  /// interval's middle when it is narrower than twice that.
  HeadingFit any_heading(geometry::Vec2 position, double preferred_rad, double keep_off_rad) const;

  /// "obstacle 'totem'", "obstacles 'a' and 'b'", "obstacle 'a' and the table's edge", ...
  std::string describe(const PoseFit& fit) const;

  const collision::CollisionWorld& world() const { return *world_; }
  const map::Bundle& bundle() const { return *bundle_; }

 private:
  const map::Bundle* bundle_;
  const collision::CollisionWorld* world_;
  collision::CollisionWorld robot_only_;  ///< the outline and no pieces: one piece at a time
};

/// A leg's goal heading was chosen by the check (it had none, and fits only at some headings).
struct ChosenHeading {
  std::size_t leg = 0;
  double heading_rad = 0.0;
  double bearing_rad = 0.0;  ///< the bearing it was chosen nearest to
};

/// The robot outline of `shape` shrunk by margin_mm (offset_polygon inwards), against the
/// bundle's pieces: a start told within that margin inside an obstacle fits it. The exact
/// outline when margin_mm <= 0 or the outline is too thin to shrink. Throws nav::Error for an
/// unknown shape.
collision::CollisionWorld make_shrunk_world(const map::Bundle& bundle, const std::string& shape,
                                            double margin_mm);

/// The check nav-run makes before the first cycle, with the first leg's shape for the start:
/// - true_start (simulation: --start with sim.start_error, where the simulated robot stands):
///   the exact outline must not touch anything (else the run reports a collision at once);
/// - the start as told: the outline shrunk by params.safety_margin_mm must not touch anything.
///   A start told up to the margin inside an obstacle is a placement error that the controller
///   backs out of (scenario start-5mm-inside-obstacle); deeper, the robot cannot be there;
/// - every goal as check_goal_feasibility checks it, with its leg's shape and the bearing from
///   the previous goal (or the start); a heading it chooses is set, with final_heading = true.
/// Throws nav::Error naming the pose and what is in the way ("goal 1 (1500, 900): the outline
/// of shape 'default', grown by the 10 mm safety margin, overlaps obstacle 'totem' at every
/// heading"). Returns the headings it chose.
/// The start part of check_mission_feasibility, for `shape` (the service's, which has no legs
/// before the robot starts). Throws nav::Error like it.
void check_start_feasibility(const map::Bundle& bundle, const std::string& shape,
                             const geometry::Pose& start, const RunParams& params,
                             const std::optional<geometry::Pose>& true_start = std::nullopt);

std::vector<ChosenHeading> check_mission_feasibility(
    const map::Bundle& bundle, Mission& mission, const geometry::Pose& start,
    const RunParams& params, const std::optional<geometry::Pose>& true_start = std::nullopt);

/// One goal: the leg's shape grown by params.safety_margin_mm (the controller's outline, which
/// never enters an overlap) must fit somewhere within params.goal_tolerance_mm of it (where the
/// robot may stop), at its heading (has_heading) or else at some heading. Checked as: the
/// outline grown by margin - tolerance (shrunk when negative) fits at the goal; the heading's
/// own tolerance is not used. Without a heading: when the grown outline fits at the goal at only
/// some headings (or, failing that, the lenient one does), returns the heading
/// Feasibility::any_heading chooses for bearing_rad (the bearing the robot arrives on), kept
/// params.heading_tolerance_rad inside; nullopt when any heading fits, or a heading was given.
/// Throws nav::Error "WHAT (x, y): the outline of shape 'S', grown by the 10 mm safety margin,
/// overlaps obstacle 'totem' at every heading, anywhere within the 20 mm goal tolerance".
std::optional<double> check_goal_feasibility(const map::Bundle& bundle, const std::string& shape,
                                             const geometry::Pose& goal, bool has_heading,
                                             double bearing_rad, const RunParams& params,
                                             const std::string& what);

/// "(1500, 900)" or "(1500, 900, 90°)": a pose in messages (mm, degrees, at most one decimal).
std::string describe_point(geometry::Vec2 p);
std::string describe_pose(const geometry::Pose& pose);
std::string describe_degrees(double rad);  ///< "12.5 deg"

/// Why a pose does not fit: "is outside the table (3000 x 2000 mm)" (the fulcrum off the table),
/// or "the outline of shape 'S'[, grown by the M mm safety margin,] overlaps obstacle 'totem'[ at
/// every heading]" (margin_mm > 0: grown by it, < 0: shrunk by -margin_mm, 0: exact).
std::string describe_misfit(const Feasibility& check, const PoseFit& fit, double margin_mm,
                            bool every_heading, double tolerance_mm = 0.0);

}  // namespace nav::run
