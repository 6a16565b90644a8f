#pragma once
// Seeded inputs shared by the benchmark programs and nav-bench, so both measure the same thing:
// collision queries and controller states on free poses, random tables, regular robot shapes,
// and loading a bundle directory or a map file (built on the spot).

#include <cstdint>
#include <string>
#include <vector>

#include "nav/collision/motion.hpp"
#include "nav/collision/world.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/map/bundle.hpp"

namespace nav::bench {

/// A bundle directory (read and verified) or a tablenav-map/1 file (validated and built with
/// nav-map build's defaults, without the planning artefacts). Throws nav::Error.
map::Bundle load_bundle_or_map(const std::string& path);

/// The bundle of a map already in memory (no planning artefacts): for generated tables.
map::Bundle build_bundle_of(const map::Map& map, const std::string& name);

struct CollisionQuery {
  collision::Motion motion;
  double max_progress = 0;  ///< v·T + v²/(2a): the arc the dynamic window admits (mm, or rad)
};

/// `count` queries from seeded random poses whose footprint touches nothing, wheel speeds within
/// the robot's limits, stationary motions skipped. Throws nav::Error when no free pose turns up
/// in count * 10,000 tries (a table with no room for the robot).
std::vector<CollisionQuery> random_collision_queries(const collision::CollisionWorld& world,
                                                     const map::Map& map, std::size_t count,
                                                     std::uint64_t seed);

/// `count` controller states: seeded free fulcrum positions (outside every expanded piece of
/// the shape), random headings and wheel speeds, a target 500 mm ahead (0.3 rad to the left)
/// so the cycle samples instead of turning in place.
std::vector<dwa::CycleInput> random_cycle_inputs(const map::Bundle& bundle,
                                                 const std::string& shape, std::size_t count,
                                                 std::uint64_t seed);

dwa::RobotLimits robot_limits(const map::Robot& robot);

/// Parameters that make the controller sample every cycle (turn-in-place-first off).
dwa::ControllerParams sampling_params(dwa::SamplerKind kind, int resolution);

/// What a controller's cycles count on average over `inputs` (one untimed cycle each).
struct CycleCounts {
  double samples = 0, collision_checks = 0, admissible = 0;
};
CycleCounts mean_cycle_counts(dwa::Controller& controller,
                              const std::vector<dwa::CycleInput>& inputs);

/// A map of the given table and robot with `obstacles` seeded random convex obstacles (hulls of
/// 3-8 random points in discs of radius 15-45 mm, like game elements), inside the table, free
/// to overlap; no goals.
map::Map random_table(const map::Table& table, const map::Robot& robot, int obstacles,
                      std::uint64_t seed);

/// A regular polygon with `vertices` corners on a circle of circumradius_mm about the fulcrum,
/// counter-clockwise, the first vertex straight ahead.
geometry::Polygon regular_robot(int vertices, double circumradius_mm);

}  // namespace nav::bench
