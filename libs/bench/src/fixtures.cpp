#include "nav/bench/fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "nav/collision/free_distance.hpp"
#include "nav/core/error.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/geometry/polygon.hpp"
#if NAV_OFFLINE_TOOLS
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#endif
#include "nav/planning/nav_function.hpp"

namespace nav::bench {

map::Bundle load_bundle_or_map(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return map::read_bundle(path);
  if (!fs::is_regular_file(path, ec)) {
    throw Error("'" + path + "': no such bundle directory or map file");
  }
#if NAV_OFFLINE_TOOLS
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return map::build_bundle(map::load_map_file(path), path, bytes.str());
#else
  throw Error("'" + path +
              "': a map file needs the offline tools (CGAL), which this runtime-only build "
              "(NAV_OFFLINE_TOOLS=OFF) leaves out; give a bundle directory made by nav-map build");
#endif
}

#if NAV_OFFLINE_TOOLS
map::Bundle build_bundle_of(const map::Map& map, const std::string& name) {
  return map::build_bundle(map, name, "");
}
#endif

std::vector<CollisionQuery> random_collision_queries(const collision::CollisionWorld& world,
                                                     const map::Map& map, std::size_t count,
                                                     std::uint64_t seed) {
  const map::Robot& robot = map.robot;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(0, map.table.width_mm), y(0, map.table.height_mm),
      theta(-std::numbers::pi, std::numbers::pi),
      wheel(-robot.max_wheel_speed_mm_s, robot.max_wheel_speed_mm_s);
  std::vector<CollisionQuery> out;
  out.reserve(count);
  const std::size_t max_tries = count * 10000;
  for (std::size_t tries = 0; out.size() < count; ++tries) {
    if (tries == max_tries) {
      throw Error("no free pose for the robot found in " + std::to_string(max_tries) +
                  " random tries: the table has no room to measure collision queries");
    }
    const geometry::Pose pose{x(rng), y(rng), theta(rng)};
    if (collision::footprint_touches(world, pose)) continue;
    const double vl = wheel(rng), vr = wheel(rng);
    CollisionQuery q;
    q.motion = collision::motion_from_wheel_speeds(pose, vl, vr, robot.wheel_base_mm);
    if (q.motion.kind == collision::Motion::Kind::stationary) continue;
    // Distance (or angle) covered in one cycle plus the braking distance at full deceleration.
    const double rate = collision::progress_per_s(vl, vr, robot.wheel_base_mm);
    const double accel = q.motion.kind == collision::Motion::Kind::turn_in_place
                             ? 2 * robot.max_wheel_accel_mm_s2 / robot.wheel_base_mm
                             : robot.max_wheel_accel_mm_s2;
    q.max_progress = rate * robot.cycle_s + rate * rate / (2 * accel);
    out.push_back(q);
  }
  return out;
}

std::vector<dwa::CycleInput> random_cycle_inputs(const map::Bundle& bundle,
                                                 const std::string& shape_name, std::size_t count,
                                                 std::uint64_t seed) {
  const map::ShapeGeometry* shape = bundle.find_shape(shape_name);
  if (shape == nullptr) throw Error("the bundle has no robot shape '" + shape_name + "'");
  const map::Robot& r = bundle.map.robot;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(0, bundle.map.table.width_mm),
      y(0, bundle.map.table.height_mm), th(-3.14, 3.14),
      v(-r.max_wheel_speed_mm_s, r.max_wheel_speed_mm_s);
  std::vector<dwa::CycleInput> out;
  out.reserve(count);
  const std::size_t max_tries = count * 10000;
  for (std::size_t tries = 0; out.size() < count; ++tries) {
    if (tries == max_tries) {
      throw Error("no free position for the robot found in " + std::to_string(max_tries) +
                  " random tries: the table has no room to measure controller cycles");
    }
    const geometry::Vec2 p{x(rng), y(rng)};
    bool clear = true;
    for (const auto& e : shape->pieces) clear = clear && !geometry::inside_expanded(e.expanded, p);
    if (!clear) continue;
    dwa::CycleInput in;
    const double heading = th(rng);
    in.pose = {p.x, p.y, heading};
    in.target = {p.x + 500 * std::cos(heading + 0.3), p.y + 500 * std::sin(heading + 0.3)};
    in.measured = {v(rng), v(rng)};
    out.push_back(in);
  }
  return out;
}

dwa::RobotLimits robot_limits(const map::Robot& r) {
  return {r.wheel_base_mm, {r.max_wheel_speed_mm_s, r.max_wheel_accel_mm_s2}, r.cycle_s};
}

CycleCounts mean_cycle_counts(dwa::Controller& controller,
                              const std::vector<dwa::CycleInput>& inputs) {
  CycleCounts c;
  for (const auto& in : inputs) {
    const dwa::CycleResult r = controller.cycle(in);
    c.samples += r.stats.examined;
    c.collision_checks += r.stats.checks;
    c.admissible += r.stats.admissible;
  }
  const double n = static_cast<double>(inputs.size());
  c.samples /= n;
  c.collision_checks /= n;
  c.admissible /= n;
  return c;
}

dwa::ControllerParams sampling_params(dwa::SamplerKind kind, int resolution) {
  dwa::ControllerParams p;
  p.sampler.kind = kind;
  p.sampler.resolution = resolution;
  p.turn_first_threshold_rad = 1e9;
  return p;
}

namespace {

// Hull of 3-8 random points in a disc (Andrew's monotone chain), counter-clockwise.
geometry::Polygon random_convex(std::mt19937_64& rng, geometry::Vec2 center, double r_mm) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<geometry::Vec2> pts;
  const int n = 3 + static_cast<int>(u(rng) * 6);
  for (int i = 0; i < n; ++i) {
    const double a = u(rng) * 2 * std::numbers::pi, r = r_mm * (0.3 + 0.7 * u(rng));
    pts.push_back(center + geometry::Vec2{std::cos(a), std::sin(a)} * r);
  }
  return geometry::convex_hull(std::move(pts));
}

}  // namespace

map::Map random_table(const map::Table& table, const map::Robot& robot, int obstacles,
                      std::uint64_t seed) {
  map::Map m;
  m.name = "random-" + std::to_string(obstacles);
  m.table = table;
  m.robot = robot;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double min_r = 15, max_r = 45;
  while (static_cast<int>(m.obstacles.size()) < obstacles) {
    const geometry::Vec2 c{max_r + u(rng) * (table.width_mm - 2 * max_r),
                           max_r + u(rng) * (table.height_mm - 2 * max_r)};
    geometry::Polygon p = random_convex(rng, c, min_r + (max_r - min_r) * u(rng));
    if (p.size() < 3 || geometry::area(p) < 50) continue;  // degenerate hull: draw again
    map::Obstacle o;
    o.name = "o" + std::to_string(m.obstacles.size());
    o.polygon = std::move(p);
    m.obstacles.push_back(std::move(o));
  }
  return m;
}

geometry::Polygon regular_robot(int vertices, double circumradius_mm) {
  geometry::Polygon p;
  for (int i = 0; i < vertices; ++i) {
    const double a = 2 * std::numbers::pi * i / vertices;
    p.push_back({circumradius_mm * std::cos(a), circumradius_mm * std::sin(a)});
  }
  return p;
}

}  // namespace nav::bench
