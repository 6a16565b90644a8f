#pragma once
// The controller cycle (Maróti et al., Sections IV–V): state + map + goal -> the next wheel-speed
// command. Build once (buffers are sized then); `cycle` never allocates and never throws.
//
// Rankings (lower score is better; rejected samples score +inf):
//   dwa       G = alpha * heading + beta * clearance + gamma * velocity, each term min-max
//             normalised to [0, 1] over the admissible set (in place of Fox et al.'s smoothing
//             sigma, which needs a lattice three of the four samplers do not have); score = -G.
//   gdwa-rhc  NF at the fulcrum's position after the horizon T_h along the sample's arc;
//             unreachable (+inf) positions are rejected.
// Options the paper found necessary: no-reverse; turn in place first when the heading error to
// the path exceeds a threshold (GDWA/RHC alone never turns in place and stalls in narrow
// passages); braking along the current arc when nothing is admissible or the budget is 0.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/sampler.hpp"
#include "nav/dwa/window.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::dwa {

enum class Ranking : std::uint8_t {
  dwa = 0,       ///< heading, clearance and velocity towards a target point
  gdwa_rhc = 1,  ///< descend the navigation function over a receding horizon
};
const char* to_string(Ranking ranking);  ///< "dwa", "gdwa-rhc"
std::optional<Ranking> parse_ranking(std::string_view name);

/// A navigation function: distance to the goal through free space, mm; +inf where unreachable.
/// The planning library's NF grid implements it (bilinear reads); tests use synthetic fields.
class NavigationField {
 public:
  virtual ~NavigationField() = default;
  virtual double value_mm(geometry::Vec2 p) const = 0;
  /// Step for the finite-difference gradient (the grid's cell size).
  virtual double resolution_mm() const = 0;
};

/// Direction of steepest descent of the field at p (unit), or nullopt where the gradient is not
/// finite or vanishes (at the goal, next to unreachable cells).
std::optional<geometry::Vec2> descent_direction(const NavigationField& field, geometry::Vec2 p);

struct DwaWeights {
  double heading = 0.6;    ///< alpha: facing the target after one cycle
  double clearance = 0.2;  ///< beta: free distance along the arc, up to the lookahead
  double velocity = 0.2;   ///< gamma: forward speed
};

struct RobotLimits {
  double wheel_base_mm = 0.0;
  WheelLimits wheels;
  double cycle_s = 0.0;
};

struct ControllerParams {
  Ranking ranking = Ranking::dwa;
  SamplerConfig sampler;
  DwaWeights weights;
  double clearance_lookahead_mm = 600.0;  ///< dwa: clearance term saturates here
  double horizon_s = 0.5;                 ///< gdwa-rhc: T_h
  bool no_reverse = false;
  /// Turn in place first when |heading error| exceeds this (rad); +inf disables it.
  double turn_first_threshold_rad = 1.2;
  int max_checks = 1 << 30;    ///< collision checks per cycle (0: brake)
  double time_budget_s = 0.0;  ///< deadline per cycle; 0 = none
  /// The rankings' poses from the start heading's sine and cosine, computed once per cycle
  /// (collision::pose_after with start_heading), and the samplers' fast collision paths
  /// (overrides sampler.fast_paths). false: the plain reference arithmetic, the same ranking to
  /// within rounding, slower (reference timing and tests).
  bool fast_paths = true;
  /// Moving discs (CycleInput::discs): how long a sample's robot stays checked where its
  /// braking motion stops it (s). A robot must never stop where an opponent that does not give
  /// way arrives before it can leave again (from standing, ~0.8 s to clear a 300 mm lane):
  /// longer keeps it farther out of an opponent's predicted way, and leaves fewer samples
  /// admissible when one comes straight at it.
  double disc_dwell_s = 2.0;
  /// Exact moving-disc checks per cycle at most (each ~100 µs): samples near a tracked robot
  /// that the cheap circle test cannot clear and the budget does not reach are not admissible.
  /// 0 by default: the exact check changed nothing measurable in the soak (docs/sensing.md).
  int max_disc_checks = 0;
};

struct CycleInput {
  geometry::Pose pose;    ///< dead-reckoned pose of the fulcrum
  WheelSpeeds measured;   ///< wheel speeds now
  geometry::Vec2 target;  ///< dwa: the point to steer to (the current waypoint)
  /// dwa: the target is where the robot must stop (the goal, not a waypoint on the way): speeds
  /// from which the robot could not brake before it (v^2 / 2a beyond the distance) are ranked out.
  bool stop_at_target = false;
  const NavigationField* field = nullptr;               ///< gdwa-rhc: the goal's NF
  std::span<const collision::MovingObstacle> moving{};  ///< opponents this cycle
  /// Tracked robots moving at constant velocity, checked with disc_check (which holds this
  /// world's robot outline); none when disc_check is null.
  const collision::MovingDiscCheck* disc_check = nullptr;
  std::span<const collision::MovingDisc> discs{};
  /// A lower wheel-speed limit for this cycle (mm/s; near a tracked robot, say). A robot faster
  /// than it brakes at the acceleration limit towards it.
  double speed_cap_mm_s = std::numeric_limits<double>::infinity();
};

enum class CycleStatus : std::uint8_t {
  ok = 0,                          ///< a ranked admissible command
  turning_in_place = 1,            ///< turning towards the path first (or braking to do so)
  braking_nothing_admissible = 2,  ///< no admissible sample: braking along the current arc
  braking_no_budget = 3,           ///< the budget allowed no check: braking along the arc
  invalid_input = 4,               ///< non-finite pose or speeds, or no field for gdwa-rhc
};
const char* to_string(CycleStatus status);

struct CycleResult {
  WheelSpeeds command;
  CycleStatus status = CycleStatus::ok;
  int chosen = -1;  ///< index into samples() of the chosen sample, -1 when braking
  SampleStats stats;
  DynamicWindow window;
  double heading_error_rad = 0.0;  ///< desired direction minus heading
};

class Controller {
 public:
  Controller(const collision::CollisionWorld& world, const RobotLimits& limits,
             const ControllerParams& params);

  CycleResult cycle(const CycleInput& input);

  /// The samples of the last cycle with their flags and scores (the debug record nav-render
  /// draws); valid until the next cycle.
  std::span<const Sample> samples() const { return samples_.samples(); }
  const ControllerParams& params() const { return params_; }
  ControllerParams& params() { return params_; }
  /// Switches the robot shape (e.g. arm_open): the world must outlive the controller.
  void set_world(const collision::CollisionWorld& world) { world_ = &world; }
  const collision::CollisionWorld& world() const { return *world_; }
  /// The robot's real outline (SamplingContext::exact_world; null: none). Must outlive the
  /// controller.
  void set_exact_world(const collision::CollisionWorld* exact) { exact_world_ = exact; }
  const RobotLimits& limits() const { return limits_; }

 private:
  void rank_dwa(const CycleInput& input);
  void rank_gdwa(const CycleInput& input);
  CycleResult turn_first(const CycleInput& input, const SamplingContext& context,
                         double heading_error_rad, CycleResult result);

  const collision::CollisionWorld* world_;
  const collision::CollisionWorld* exact_world_ = nullptr;
  RobotLimits limits_;
  ControllerParams params_;
  SampleSet samples_;
  struct Terms {
    double heading, clearance, velocity;
  };
  std::vector<Terms> terms_;  ///< dwa ranking scratch, one per sample slot
  std::uint64_t cycle_index_ = 0;
  int disc_exact_left_ = 0;  ///< exact moving-disc checks left this cycle
  std::array<collision::MovingDisc, collision::MovingDiscCheck::kMaxDiscs> relevant_{};
  std::span<const collision::MovingDisc> relevant_discs(const CycleInput& input);
};

}  // namespace nav::dwa
