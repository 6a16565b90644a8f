#include "nav/run/shapes.hpp"

#include "nav/collision/free_distance.hpp"
#include "nav/core/error.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/goal_nav_function.hpp"

namespace nav::run {

namespace {
// The NF of a goal given by coordinates: computed at start-up, so only within a corridor round
// the tangent-graph path to it from where the leg starts (fast enough for start-up on the robot).
constexpr double kCoordinateGoalResolution_mm = 10.0;
constexpr double kCoordinateGoalCorridor_mm = 1200.0;
}  // namespace

const collision::CollisionWorld& ShapeRuntime::world_at(const geometry::Pose& pose,
                                                        bool stalled_now) const {
  if (!stalled_now || !stalled || !collision::footprint_touches(world, pose)) return world;
  return *stalled;
}

MissionGeometry::MissionGeometry(const map::Bundle& bundle, const Mission& mission,
                                 const geometry::Pose& start, const RunParams& params) {
  for (const Leg& leg : mission.legs) {
    if (shapes_.count(leg.shape) != 0) continue;
    const map::ShapeGeometry* geometry = bundle.find_shape(leg.shape);
    if (geometry == nullptr) throw Error("the bundle has no robot shape '" + leg.shape + "'");
    ShapeRuntime& s = shapes_[leg.shape];
    s.world = collision::make_collision_world(bundle, leg.shape, params.safety_margin_mm);
    if (params.safety_margin_mm > 0) {
      s.stalled = collision::make_collision_world(bundle, leg.shape,
                                                  kStalledMarginShare * params.safety_margin_mm);
    }
    s.exact = collision::make_collision_world(bundle, leg.shape);
    s.graph = planning::load_tangent_graph(bundle, leg.shape);
    s.radius_mm = geometry->radius_mm;
    s.planner = std::make_unique<planning::PathPlanner>(s.graph, s.radius_mm);
  }
  for (const Leg& leg : mission.legs) leg_shape_.push_back(&shapes_.at(leg.shape));
  computed_.reserve(mission.legs.size());  // leg_grid_ points into it
  leg_grid_.assign(mission.legs.size(), nullptr);
  geometry::Vec2 from = start.position();
  for (std::size_t i = 0; i < mission.legs.size(); ++i) {
    const Leg& leg = mission.legs[i];
    if (leg.ranking.value_or(params.controller.ranking) == dwa::Ranking::gdwa_rhc) {
      leg_grid_[i] =
          leg.goal_name.empty() ? nullptr : bundle.find_nav_grid(leg.goal_name, leg.shape);
      if (leg_grid_[i] == nullptr) {
        planning::GoalNavOptions nf;
        nf.resolution_mm = kCoordinateGoalResolution_mm;
        nf.corridor_mm = kCoordinateGoalCorridor_mm;
        computed_.push_back(planning::goal_nav_function(bundle, leg.shape, leg.goal.position(),
                                                        std::span(&from, 1), nf));
        leg_grid_[i] = &computed_.back();
      }
    }
    from = leg.goal.position();
  }
}

}  // namespace nav::run
