#include "nav/run/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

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

namespace {
std::size_t wider_index(double base_mm, double margin_mm, std::size_t count) {
  if (!(margin_mm > base_mm + 1e-9) || count == 0) return 0;  // NaN: the base margin
  const double steps = std::ceil((margin_mm - base_mm) / kMarginStep_mm - 1e-9);
  return static_cast<std::size_t>(std::min(steps, static_cast<double>(count)));
}
}  // namespace

const collision::CollisionWorld& ShapeRuntime::world_at(const geometry::Pose& pose,
                                                        bool stalled_now, double margin_mm) const {
  if (stalled_now && stalled && collision::footprint_touches(world, pose)) return *stalled;
  const std::size_t k = wider_index(base_margin_mm, margin_mm, wider.size());
  return k == 0 ? world : wider[k - 1];
}

double ShapeRuntime::margin_at(double margin_mm) const {
  const std::size_t k = wider_index(base_margin_mm, margin_mm, wider.size());
  return k == 0 ? base_margin_mm : wider_mm[k - 1];
}

namespace {
std::vector<std::string> shape_names_of(const Mission& mission) {
  std::vector<std::string> names;
  for (const Leg& leg : mission.legs) {
    if (std::find(names.begin(), names.end(), leg.shape) == names.end()) names.push_back(leg.shape);
  }
  return names;
}
}  // namespace

ShapeSet::ShapeSet(const map::Bundle& bundle, const std::vector<std::string>& names,
                   const RunParams& params) {
  for (const std::string& name : names) {
    if (shapes_.count(name) != 0) continue;
    const map::ShapeGeometry* geometry = bundle.find_shape(name);
    if (geometry == nullptr) throw Error("the bundle has no robot shape '" + name + "'");
    ShapeRuntime& s = shapes_[name];
    s.world = collision::make_collision_world(bundle, name, params.safety_margin_mm);
    if (params.safety_margin_mm > 0) {
      s.stalled = collision::make_collision_world(bundle, name,
                                                  kStalledMarginShare * params.safety_margin_mm);
    }
    s.base_margin_mm = params.safety_margin_mm;
    for (double m = params.safety_margin_mm + kMarginStep_mm;
         m < params.max_safety_margin_mm + kMarginStep_mm - 1e-9; m += kMarginStep_mm) {
      s.wider_mm.push_back(std::min(m, params.max_safety_margin_mm));
      s.wider.push_back(collision::make_collision_world(bundle, name, s.wider_mm.back()));
    }
    s.exact = collision::make_collision_world(bundle, name);
    s.dock = collision::make_collision_world(bundle, name, params.dock_margin_mm);
    s.roomier_dock = dwa::roomier_dock_worlds(bundle, name, params.dock_margin_mm);
    s.disc_check = std::make_unique<collision::MovingDiscCheck>(s.exact);
    s.graph = planning::load_tangent_graph(bundle, name);
    s.radius_mm = geometry->radius_mm;
    s.planner = std::make_unique<planning::PathPlanner>(s.graph, s.radius_mm);
  }
}

ShapeRuntime* ShapeSet::find(const std::string& name) {
  const auto it = shapes_.find(name);
  return it == shapes_.end() ? nullptr : &it->second;
}
const ShapeRuntime* ShapeSet::find(const std::string& name) const {
  const auto it = shapes_.find(name);
  return it == shapes_.end() ? nullptr : &it->second;
}
std::vector<std::string> ShapeSet::names() const {
  std::vector<std::string> out;
  for (const auto& [name, shape] : shapes_) out.push_back(name);
  return out;
}

PreparedLeg prepare_leg(const map::Bundle& bundle, ShapeSet& shapes, const Leg& leg,
                        geometry::Vec2 from, const RunParams& params,
                        planning::PathPlanner& planner, const std::string& what) {
  PreparedLeg p;
  p.leg = leg;
  p.shape = shapes.find(leg.shape);
  if (p.shape == nullptr) throw Error("the bundle has no robot shape '" + leg.shape + "'");
  if (leg.final_heading) {
    const bool allow_reverse = !(leg.no_reverse || params.controller.no_reverse);
    const auto reachable = [&planner, from](geometry::Vec2 q) {
      return static_cast<bool>(planner.plan(from, q));
    };
    p.dock = dwa::plan_dock_with_room(p.shape->world, p.shape->roomier_dock, p.shape->dock,
                                      leg.goal, from, allow_reverse, bundle.obstacles, reachable);
    if (p.dock.kind == dwa::DockPlan::Kind::impossible) {
      throw Error(what + " cannot be docked for shape '" + leg.shape + "': " + p.dock.reason);
    }
  }
  if (leg.ranking.value_or(params.controller.ranking) == dwa::Ranking::gdwa_rhc) {
    p.bundle_grid =
        leg.goal_name.empty() ? nullptr : bundle.find_nav_grid(leg.goal_name, leg.shape);
    if (p.bundle_grid == nullptr) {
      planning::GoalNavOptions nf;
      nf.resolution_mm = kCoordinateGoalResolution_mm;
      nf.corridor_mm = kCoordinateGoalCorridor_mm;
      p.computed_grid = planning::goal_nav_function(bundle, leg.shape, leg.goal.position(),
                                                    std::span(&from, 1), nf);
    }
  }
  return p;
}

MissionGeometry::MissionGeometry(const map::Bundle& bundle, const Mission& mission,
                                 const geometry::Pose& start, const RunParams& params)
    : shapes_(bundle, shape_names_of(mission), params) {
  geometry::Vec2 from = start.position();
  legs_.reserve(mission.legs.size());
  for (std::size_t i = 0; i < mission.legs.size(); ++i) {
    const Leg& leg = mission.legs[i];
    char at[96];
    std::snprintf(at, sizeof at, "goal %zu (%.0f, %.0f, %.0f deg)", i + 1, leg.goal.x_mm,
                  leg.goal.y_mm, leg.goal.theta_rad * 180.0 / std::numbers::pi);
    legs_.push_back(
        prepare_leg(bundle, shapes_, leg, from, params, *shapes_.at(leg.shape).planner, at));
    from = leg.goal.position();
  }
}

}  // namespace nav::run
