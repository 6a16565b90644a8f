// nav::collision against a slow, obviously-correct reference, plus named degenerate cases.
//
// The reference samples the motion densely (every 0.05 mm of fulcrum travel and every 0.01° of
// rotation, whichever is finer) and decides at each sample, with exact predicates on the sampled
// double polygon, whether the robot polygon meets an obstacle (touching counts: closed sets).
// Sample 0 is left out: a contact present at the start does not block by itself (see
// docs/collision.md). Two shortcuts keep it fast without changing what it decides:
//  - samples where the robot is provably clear are not evaluated: when the double-precision
//    distance d between robot and obstacles exceeds a margin, no sample before the robot's
//    points have moved d can touch (conservative advancement);
//  - a sample whose double distance exceeds 1e-6 mm is free without asking the exact predicate.
// Besides the grid, the reference samples just after the check's answer (where the fastest robot
// point has moved 1e-8, 1e-7, 1e-6 mm more),
// so a contact shorter than a grid step is not missed by the reference.
// The check must answer between the reference's last free and first colliding sample, ±1e-6 mm.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "nav/collision/free_distance.hpp"
#include "nav/collision/motion.hpp"
#include "nav/collision/world.hpp"
#include "nav/geometry/exact.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/map/build.hpp"
#include "nav/map/load.hpp"
#include "random_polygons.hpp"
#include "test_support.hpp"

namespace {

using nav::collision::CollisionResult;
using nav::collision::CollisionStatus;
using nav::collision::CollisionWorld;
using nav::collision::ContactKind;
using nav::collision::free_distance_along;
using nav::collision::Motion;
using nav::geometry::Polygon;
using nav::geometry::Pose;
using nav::geometry::Vec2;
namespace exact = nav::geometry::exact;
constexpr double kPi = std::numbers::pi;
constexpr double kTolMm = 1e-6;

#ifdef NAV_SANITIZED
constexpr int kSanitizerDivisor = 10;  // the sanitizers slow the reference down ~10x
#else
constexpr int kSanitizerDivisor = 1;
#endif

// ---------------------------------------------------------------------------------------------
// Reference

std::vector<Polygon> world_polygons(const CollisionWorld& w) {
  std::vector<Polygon> out;
  for (const auto& p : w.pieces) {
    out.emplace_back(w.vertices.begin() + p.first, w.vertices.begin() + p.first + p.count);
  }
  return out;
}

Polygon robot_at(const CollisionWorld& w, const Pose& pose) {
  Polygon out;
  for (Vec2 v : w.robot) out.push_back(nav::geometry::to_world(pose, v));
  return out;
}

bool exact_inside(const Polygon& poly, Vec2 p) {  // p not on the boundary
  bool in = false;
  for (std::size_t j = 0, k = poly.size() - 1; j < poly.size(); k = j++) {
    const Vec2 a = poly[k], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      // Crossing of the rightward ray: p left of the upward edge a->b (or right of downward).
      const int o = exact::orientation(a, b, p);
      if ((b.y > a.y) ? o > 0 : o < 0) in = !in;
    }
  }
  return in;
}

/// Closed polygons meet (exact predicates on the double coordinates).
bool exact_meet(const Polygon& r, const Polygon& o) {
  for (std::size_t j = 0; j < r.size(); ++j) {
    for (std::size_t i = 0; i < o.size(); ++i) {
      if (exact::segments_intersect(r[j], r[(j + 1) % r.size()], o[i], o[(i + 1) % o.size()])) {
        return true;
      }
    }
  }
  return exact_inside(o, r[0]) || exact_inside(r, o[0]);
}

double seg_dist(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (exact::segments_intersect(a, b, c, d)) return 0;
  return std::min(
      {nav::geometry::distance_to_segment(a, c, d), nav::geometry::distance_to_segment(b, c, d),
       nav::geometry::distance_to_segment(c, a, b), nav::geometry::distance_to_segment(d, a, b)});
}

double boundary_distance(const Polygon& r, const Polygon& o) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < r.size(); ++j) {
    for (std::size_t i = 0; i < o.size(); ++i) {
      d = std::min(d, seg_dist(r[j], r[(j + 1) % r.size()], o[i], o[(i + 1) % o.size()]));
    }
  }
  return d;
}

struct Reference {
  const CollisionWorld* world = nullptr;
  std::vector<Polygon> obstacles;  // world pieces, then moving obstacles
};

struct Bracket {
  double last_free = 0;         // progress of the last free sample before the first collision
  double first_colliding = -1;  // -1: no colliding sample up to the maximum
  long evaluated = 0;
};

double progress_step(const Motion& m) {
  const double rot = 0.01 * kPi / 180;
  switch (m.kind) {
    case Motion::Kind::turn_in_place:
      return rot;
    case Motion::Kind::arc:
      return std::min(0.05, rot / std::abs(m.curvature_per_mm));
    default:
      return 0.05;
  }
}

/// Largest displacement of any robot point per unit of progress.
double displacement_per_progress(const CollisionWorld& w, const Motion& m) {
  if (m.kind == Motion::Kind::straight) return 1.0;
  const Vec2 c = nav::collision::rotation_center(m);
  double far = 0;
  for (Vec2 v : robot_at(w, m.start)) far = std::max(far, nav::geometry::distance(v, c));
  return m.kind == Motion::Kind::arc ? far * std::abs(m.curvature_per_mm) : far;
}

/// Exact contact at one sample; `clearance` gets the double distance when clear.
bool sample_collides(const Reference& ref, const std::vector<int>& near, const Polygon& robot,
                     double* clearance) {
  double d = std::numeric_limits<double>::infinity();
  for (int k : near) {
    const Polygon& o = ref.obstacles[k];
    const double dk = boundary_distance(robot, o);
    if (dk > 1e-6) {
      // Clear of the boundary: either apart or one inside the other.
      if (exact_inside(o, robot[0]) || exact_inside(robot, o[0])) return true;
      d = std::min(d, dk);
      continue;
    }
    if (exact_meet(robot, o)) return true;
    d = std::min(d, dk);
  }
  *clearance = d;
  return false;
}

Bracket reference_bracket(const Reference& ref, const Motion& m, double max_progress,
                          const CollisionResult& answer, bool dense) {
  const CollisionWorld& w = *ref.world;
  // Obstacles the robot can reach at all: within the fulcrum's travel plus the circumradius.
  const double travel = nav::collision::travel_mm(m, max_progress);
  std::vector<int> near;
  for (std::size_t k = 0; k < ref.obstacles.size(); ++k) {
    const auto box = nav::geometry::bounding_box(ref.obstacles[k]);
    if (box.inflated(travel + w.robot_radius_mm + 1).contains(m.start.position())) {
      near.push_back(static_cast<int>(k));
    }
  }
  const double step = progress_step(m);
  const double disp = displacement_per_progress(w, m) * step;  // per sample, upper bound
  const long samples = static_cast<long>(std::ceil(max_progress / step));
  Bracket b;
  b.last_free = 0;
  long k = 1;
  while (k <= samples) {
    const double s = std::min(static_cast<double>(k) * step, max_progress);
    double clearance = 0;
    ++b.evaluated;
    if (sample_collides(ref, near, robot_at(w, nav::collision::pose_after(m, s)), &clearance)) {
      b.first_colliding = s;
      break;
    }
    b.last_free = s;
    long jump = 0;
    if (!dense && disp > 0 && clearance > 2e-6) {
      // In double first: an infinite clearance (nothing near) does not fit a long.
      const double room = std::floor((clearance - 1e-6) / disp);
      jump = room < static_cast<double>(samples - k) ? static_cast<long>(room) : samples - k;
    }
    if (jump > 0) {
      k += jump;
      b.last_free = std::min(static_cast<double>(k) * step, max_progress);
    }
    ++k;
  }
  // Extra samples just after the check's answer.
  if (answer.status == CollisionStatus::contact) {
    // Offsets in mm of the fastest robot point's displacement.
    const double unit = 1.0 / std::max(displacement_per_progress(w, m), 1e-300);
    for (double delta : {1e-8, 1e-7, 1e-6}) {
      const double s = answer.progress + delta * unit;
      if (s > max_progress || s <= 0) continue;
      if (b.first_colliding >= 0 && s >= b.first_colliding) continue;
      double clearance = 0;
      if (sample_collides(ref, near, robot_at(w, nav::collision::pose_after(m, s)), &clearance)) {
        b.first_colliding = s;
        // Grid samples below it were all shown free.
        b.last_free = std::min(b.last_free, std::floor(s / step) * step);
        break;
      }
      if (s > b.last_free && (b.first_colliding < 0 || s < b.first_colliding)) b.last_free = s;
    }
  }
  return b;
}

/// Depth of every vertex of one polygon inside the other (robot vertices, then obstacle
/// vertices; 0 when outside), for every nearby obstacle.
std::vector<double> vertex_depths(const Reference& ref, const CollisionWorld& w, const Pose& pose) {
  const Polygon robot = robot_at(w, pose);
  std::vector<double> out;
  for (const Polygon& o : ref.obstacles) {
    if (nav::geometry::distance(o[0], pose.position()) > 1e5) continue;
    for (Vec2 v : robot) {
      out.push_back(exact_inside(o, v) ? nav::geometry::distance_to_boundary(o, v) : 0.0);
    }
    for (Vec2 v : o) {
      out.push_back(exact_inside(robot, v) ? nav::geometry::distance_to_boundary(robot, v) : 0.0);
    }
  }
  return out;
}

double start_depth(const Reference& ref, const CollisionWorld& w, const Pose& pose) {
  const auto d = vertex_depths(ref, w, pose);
  return d.empty() ? 0.0 : *std::max_element(d.begin(), d.end());
}

// ---------------------------------------------------------------------------------------------
// Random cases

using Rng = nav::test::Rng;
using nav::test::uniform;
using nav::test::uniform_int;

Polygon random_robot(Rng& rng) {
  for (;;) {
    nav::test::StarOptions o;
    o.n = uniform_int(rng, 3, 12);
    o.r_min_mm = uniform(rng, 20, 120);
    o.r_max_mm = o.r_min_mm + uniform(rng, 1, 200);
    o.grid_mm = uniform(rng, 0, 1) < 0.5 ? 1.0 : 0.01;
    Polygon p = nav::test::random_star(rng, o);
    nav::geometry::make_counter_clockwise(p);
    if (p.size() >= 3 && nav::geometry::locate(p, {0, 0}, 1e-6) == nav::geometry::Side::inside) {
      return p;
    }
  }
}

Polygon random_convex(Rng& rng, Vec2 center, double size_mm) {
  for (;;) {
    const int n = uniform_int(rng, 3, 9);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(uniform(rng, 0, 2 * kPi));
    std::sort(angles.begin(), angles.end());
    const double rx = size_mm * uniform(rng, 0.2, 1.0), ry = size_mm * uniform(rng, 0.2, 1.0);
    const double rot = uniform(rng, 0, kPi);
    Polygon p;
    for (double a : angles) {
      const Vec2 e{rx * std::cos(a), ry * std::sin(a)};
      p.push_back(center + nav::geometry::rotated(e, rot));
    }
    // Points on an ellipse in angle order: convex. Drop near-degenerate ones.
    bool ok = p.size() >= 3;
    for (std::size_t i = 0; ok && i < p.size(); ++i) {
      const Vec2 a = p[i], b = p[(i + 1) % p.size()], c = p[(i + 2) % p.size()];
      ok = nav::geometry::distance(a, b) > 1.0 && nav::geometry::orient(a, b, c) > 1.0;
    }
    if (ok) return p;
  }
}

std::vector<nav::map::ExpandedPieceRef> expand_all(const std::vector<Polygon>& pieces,
                                                   double radius_mm) {
  std::vector<nav::map::ExpandedPieceRef> out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    out.push_back({static_cast<int>(i), 0, nav::geometry::expand(pieces[i], radius_mm)});
  }
  return out;
}

const nav::map::Bundle& bundle_for(const std::string& map_file) {
  static std::vector<std::pair<std::string, nav::map::Bundle>> cache;
  for (const auto& [name, b] : cache) {
    if (name == map_file) return b;
  }
  const std::string path = nav::test::source_path("maps/" + map_file);
  const nav::map::Map map = nav::map::load_map_file(path);
  cache.emplace_back(map_file, nav::map::build_bundle(map, path, ""));
  return cache.back().second;
}

/// The convex pieces of a bundle (obstacles and borders), for a robot of any radius.
std::vector<Polygon> bundle_pieces(const nav::map::Bundle& b) {
  std::vector<Polygon> out;
  for (const auto& o : b.obstacles) {
    for (const auto& p : o.pieces) out.push_back(p);
  }
  return out;
}

struct Scene {
  CollisionWorld world;
  Reference ref;
  nav::geometry::Box area;
  double wheel_base_mm;
};

Motion random_motion(Rng& rng, const Pose& pose, double wheel_base, double* max_progress) {
  const double pick = uniform(rng, 0, 1);
  const bool backward = uniform(rng, 0, 1) < 0.4;
  Motion m;
  if (pick < 0.15) {
    m = nav::collision::straight_motion(pose, backward);
  } else if (pick < 0.3) {
    m = nav::collision::turn_in_place_motion(pose, uniform(rng, 0, 1) < 0.5);
  } else if (pick < 0.55) {
    const double vl = uniform(rng, -800, 800), vr = uniform(rng, -800, 800);
    m = nav::collision::motion_from_wheel_speeds(pose, vl, vr, wheel_base);
  } else if (pick < 0.62) {
    // One wheel still: R = W/2.
    const double v = uniform(rng, -800, 800);
    m = uniform(rng, 0, 1) < 0.5 ? nav::collision::motion_from_wheel_speeds(pose, 0, v, wheel_base)
                                 : nav::collision::motion_from_wheel_speeds(pose, v, 0, wheel_base);
  } else {
    // Radii from 0.01 mm to 1e9 mm, log-uniform, both sides.
    const double r = std::pow(10.0, uniform(rng, -2, 9)) * (uniform(rng, 0, 1) < 0.5 ? -1 : 1);
    m = nav::collision::arc_motion(pose, 1.0 / r, backward);
  }
  if (m.kind == Motion::Kind::turn_in_place) {
    *max_progress = uniform(rng, 0, 1) < 0.1 ? 2 * kPi + 1 : uniform(rng, 0, 2 * kPi);
  } else if (m.kind == Motion::Kind::arc && std::abs(m.curvature_per_mm) > 1.0 / 50) {
    // Tight arcs: up to one revolution and a bit of fulcrum travel.
    *max_progress = uniform(rng, 0, 1.2 * 2 * kPi / std::abs(m.curvature_per_mm));
  } else {
    *max_progress = uniform(rng, 0, 1) < 0.5 ? uniform(rng, 0, 300) : uniform(rng, 0, 1200);
  }
  return m;
}

struct Stats {
  long cases = 0, contacts = 0, frees = 0, overlaps = 0, start_contacts = 0, grazes = 0;
  long evaluated = 0;
  int failures = 0;
};

bool clear(const Scene& sc, const Pose& pose) {
  const Polygon robot = robot_at(sc.world, pose);
  for (const auto& o : sc.ref.obstacles) {
    if (exact_meet(robot, o)) return false;
  }
  return true;
}

void check_case(const Scene& sc, const Motion& m, double max_progress, Stats& st,
                const std::string& what, bool dense = false) {
  const CollisionResult r = free_distance_along(sc.world, m, max_progress);
  ++st.cases;
  const auto fail = [&](const std::string& msg) {
    if (++st.failures <= 10) {
      ADD_FAILURE() << what << ": " << msg << "\n  motion " << to_string(m.kind) << " pose ("
                    << m.start.x_mm << ", " << m.start.y_mm << ", " << m.start.theta_rad << ") dir "
                    << m.direction << " curvature " << m.curvature_per_mm << " max " << max_progress
                    << "\n  result " << to_string(r.status) << " progress " << r.progress
                    << " kind " << to_string(r.contact.kind) << " piece " << r.contact.world_piece;
    }
  };
  // The same answer without steps 1-2.
  nav::collision::QueryOptions all_edges;
  all_edges.prefilter = false;
  const CollisionResult r_all = free_distance_along(sc.world, m, max_progress, all_edges);
  if (r_all.status != r.status || std::abs(r_all.progress - r.progress) > 1e-9) {
    fail("steps 1-2 change the answer: all edges give " + std::string(to_string(r_all.status)) +
         " " + std::to_string(r_all.progress));
  }
  // The fast filters (step 2's boxes, step 3's radius bands, chord points from one sine-cosine
  // pair) drop only what the plain version drops too: exactly the same answer.
  nav::collision::QueryOptions plain;
  plain.fast_filters = false;
  const CollisionResult r_plain = free_distance_along(sc.world, m, max_progress, plain);
  if (r_plain.status != r.status || r_plain.progress != r.progress ||
      r_plain.start_overlap != r.start_overlap || r_plain.contact.kind != r.contact.kind ||
      r_plain.contact.world_piece != r.contact.world_piece ||
      r_plain.contact.obstacle_edge != r.contact.obstacle_edge ||
      r_plain.contact.obstacle_vertex != r.contact.obstacle_vertex ||
      r_plain.contact.robot_vertex != r.contact.robot_vertex ||
      r_plain.contact.robot_edge != r.contact.robot_edge) {
    fail("the fast filters change the answer: plain gives " +
         std::string(to_string(r_plain.status)) + " " + std::to_string(r_plain.progress) + " " +
         to_string(r_plain.contact.kind));
  }
  const double d0 = start_depth(sc.ref, sc.world, m.start);
  if (r.start_overlap) {
    ++st.overlaps;
    if (d0 <= 0 && clear(sc, m.start)) fail("reports an overlap the reference does not see");
    // Allowed motions do not deepen the overlap right away; blocked ones do not make it shallower.
    const double unit =
        m.kind == Motion::Kind::turn_in_place ? 1.0 / sc.world.robot_radius_mm : 1.0;
    const double probe = std::min(1e-3 * unit, 1e-4 / displacement_per_progress(sc.world, m));
    // Deepening: a vertex inside the other polygon gets deeper (docs/collision.md).
    const auto depths0 = vertex_depths(sc.ref, sc.world, m.start);
    const auto deepest_gain = [&](double s) {
      const auto depths1 = vertex_depths(sc.ref, sc.world, nav::collision::pose_after(m, s));
      double gain = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < depths0.size(); ++i) {
        if (depths0[i] > 1e-6) gain = std::max(gain, depths1[i] - depths0[i]);
      }
      return gain;
    };
    if (r.status == CollisionStatus::already_overlapping) {
      if (probe <= max_progress && deepest_gain(probe) < -1e-9) {
        fail("blocked, yet no vertex inside gets deeper");
      }
    } else if (r.progress >= probe && deepest_gain(probe) > 1e-6) {
      fail("allowed, yet a vertex inside gets deeper by " + std::to_string(deepest_gain(probe)));
    } else {
      // Nor later along the allowed progress: an arc can turn a vertex that first moves out
      // back in (first_deeper_angle).
      const double upto = std::min(r.progress, max_progress);
      for (int k = 1; k <= 64; ++k) {
        const double s = upto * k / 64.0;
        if (deepest_gain(s) > 1e-6) {
          fail("allowed, yet a vertex inside is deeper by " + std::to_string(deepest_gain(s)) +
               " at progress " + std::to_string(s));
          break;
        }
      }
    }
    return;
  }
  if (d0 > 1e-6) {
    fail("start pose overlaps by " + std::to_string(d0) + " mm, not reported");
    return;
  }
  const Bracket b = reference_bracket(sc.ref, m, max_progress, r, dense);
  st.evaluated += b.evaluated;
  const double tol =
      m.kind == Motion::Kind::turn_in_place ? kTolMm / sc.world.robot_radius_mm : kTolMm;
  if (b.first_colliding >= 0) {
    ++st.contacts;
    if (r.progress > b.first_colliding + tol) {
      fail("reports more free progress than the reference: first colliding sample " +
           std::to_string(b.first_colliding));
    }
  } else {
    ++st.frees;
  }
  if (r.progress < b.last_free - tol) {
    std::string diag;
    for (double ds : {-1e-6, 0.0, 1e-9, 1e-8, 1e-7, 1e-6}) {
      const Polygon robot = robot_at(sc.world, nav::collision::pose_after(m, r.progress + ds));
      double dmin = 1e300;
      bool meet = false;
      for (const auto& o : sc.ref.obstacles) {
        dmin = std::min(dmin, boundary_distance(robot, o));
        meet = meet || exact_meet(robot, o);
      }
      diag += " [" + std::to_string(ds) + ": d " + std::to_string(dmin * 1e9) + "e-9 meet " +
              std::to_string(meet) + "]";
    }
    fail("stops before the reference's last free sample " + std::to_string(b.last_free) +
         " (first colliding " + std::to_string(b.first_colliding) + ")\n  " + diag);
  }
}

/// Pose with the robot clear of every obstacle (or, when allow_overlap, anywhere).
Pose random_pose(Rng& rng, const Scene& sc) {
  return {uniform(rng, sc.area.min.x, sc.area.max.x), uniform(rng, sc.area.min.y, sc.area.max.y),
          uniform(rng, -kPi, kPi)};
}

/// Puts robot vertex j on a point of piece edge i (start contact, rounding either side).
Pose pose_in_contact(Rng& rng, const Scene& sc, double theta) {
  const auto& pieces = sc.ref.obstacles;
  const Polygon& o = pieces[uniform_int(rng, 0, static_cast<int>(pieces.size()) - 1)];
  const int i = uniform_int(rng, 0, static_cast<int>(o.size()) - 1);
  const Vec2 a = o[i], b = o[(i + 1) % o.size()];
  const Vec2 q = a + (b - a) * uniform(rng, 0.05, 0.95);
  const Vec2 v = sc.world.robot[uniform_int(rng, 0, static_cast<int>(sc.world.robot.size()) - 1)];
  const Vec2 f = q - nav::geometry::rotated(v, theta);
  return {f.x, f.y, theta};
}

/// A motion whose robot vertex passes within `gap_mm` of an obstacle vertex (grazing).
bool grazing_case(Rng& rng, const Scene& sc, double wheel_base, Pose* pose, Motion* motion,
                  double* max_progress) {
  const auto& pieces = sc.ref.obstacles;
  const Polygon& o = pieces[uniform_int(rng, 0, static_cast<int>(pieces.size()) - 1)];
  const Vec2 q = o[uniform_int(rng, 0, static_cast<int>(o.size()) - 1)];
  const Vec2 v = sc.world.robot[uniform_int(rng, 0, static_cast<int>(sc.world.robot.size()) - 1)];
  const double gap = (uniform(rng, 0, 1) < 0.5 ? -1 : 1) * std::pow(10.0, uniform(rng, -6, -2));
  const double theta = uniform(rng, -kPi, kPi);
  Pose p0{0, 0, theta};
  Motion m;
  double dummy = 0;
  m = random_motion(rng, p0, wheel_base, &dummy);
  if (m.kind == Motion::Kind::stationary) return false;
  const Vec2 vw = nav::geometry::rotated(v, theta);  // vertex relative to the fulcrum
  Vec2 f;
  if (m.kind == Motion::Kind::straight) {
    // The vertex's line passes `gap` beside q, reaching it after some travel.
    const Vec2 u = Vec2{std::cos(theta), std::sin(theta)} * m.direction;
    const double before = uniform(rng, 1, 300);
    f = q - u * before + nav::geometry::perp(u) * gap - vw;
    *max_progress = before + uniform(rng, 0, 100);
  } else {
    const Vec2 c_rel = nav::collision::rotation_center(m) - p0.position();  // centre - fulcrum
    const double rho = nav::geometry::distance(vw, c_rel);
    if (rho < 1e-3 || rho > 1e7) return false;
    // Centre at distance rho + gap from q, in a random direction.
    const double phi = uniform(rng, -kPi, kPi);
    const Vec2 c = q + Vec2{std::cos(phi), std::sin(phi)} * (rho + gap);
    f = c - c_rel;
    *max_progress = m.kind == Motion::Kind::turn_in_place
                        ? 2 * kPi
                        : std::min(2 * kPi / std::abs(m.curvature_per_mm), 1500.0);
  }
  *pose = {f.x, f.y, theta};
  m.start = *pose;
  *motion = m;
  return true;
}

void run_scene(Rng& rng, const Scene& sc, long until_cases, Stats& st, const std::string& name,
               bool dense, double max_cap) {
  for (int c = 0; st.cases < until_cases; ++c) {
    const double kind = uniform(rng, 0, 1);
    Pose pose;
    Motion m;
    double max_progress = 0;
    if (kind < 0.12) {
      // Starting in contact (the rest of the robot may overlap: then the overlap rules apply).
      pose = pose_in_contact(rng, sc, uniform(rng, -kPi, kPi));
      m = random_motion(rng, pose, sc.wheel_base_mm, &max_progress);
      ++st.start_contacts;
    } else if (kind < 0.24) {
      if (!grazing_case(rng, sc, sc.wheel_base_mm, &pose, &m, &max_progress)) continue;
      if (!clear(sc, pose)) continue;
      ++st.grazes;
    } else if (kind < 0.3) {
      // Anywhere: drift overlaps included.
      pose = random_pose(rng, sc);
      m = random_motion(rng, pose, sc.wheel_base_mm, &max_progress);
    } else {
      int tries = 0;
      do pose = random_pose(rng, sc);
      while (!clear(sc, pose) && ++tries < 50);
      m = random_motion(rng, pose, sc.wheel_base_mm, &max_progress);
    }
    if (m.kind == Motion::Kind::stationary) continue;
    max_progress = std::min(max_progress, max_cap);
    check_case(sc, m, max_progress, st, name + " case " + std::to_string(c), dense);
    if (st.failures > 10) return;
  }
}

void run_random(long total_cases, Stats& st, std::uint64_t seed, bool dense = false,
                double max_cap = 1e300) {
  Rng rng(seed);
  const char* maps[] = {"eurobot.yaml", "paper-fig5.yaml", "concave-fig1.yaml", "u-trap.yaml"};
  for (int scene = 0; st.cases < total_cases && st.failures <= 10; ++scene) {
    Polygon robot = random_robot(rng);
    std::vector<Polygon> pieces;
    nav::geometry::Box area;
    const double wheel_base = uniform(rng, 80, 400);
    if (scene % 2 == 0) {
      const auto& b = bundle_for(maps[(scene / 2) % 4]);
      pieces = bundle_pieces(b);
      area = {{-100, -100}, {b.map.table.width_mm + 100, b.map.table.height_mm + 100}};
    } else {
      const int n = uniform_int(rng, 3, 25);
      for (int i = 0; i < n; ++i) {
        pieces.push_back(random_convex(rng, {uniform(rng, 0, 2000), uniform(rng, 0, 2000)},
                                       uniform(rng, 5, 300)));
      }
      area = {{-200, -200}, {2200, 2200}};
    }
    const double radius = nav::geometry::expansion_radius(robot);
    Scene sc{nav::collision::make_collision_world(robot, expand_all(pieces, radius)),
             {},
             area,
             wheel_base};
    sc.ref = Reference{&sc.world, world_polygons(sc.world)};
    const long target = std::min(st.cases + 50, total_cases);
    run_scene(rng, sc, target, st, "scene " + std::to_string(scene), dense, max_cap);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

// 200,000 cases with NAV_LONG_TESTS=1, 20,000 by default (2,000 under the sanitizers).
TEST(CollisionRandom, AgreesWithDenseSamplingReference) {
  Stats st;
  run_random(nav::test::scaled(20000) / kSanitizerDivisor, st, 20240604);
  std::printf(
      "cases %ld: %ld contacts, %ld free, %ld start overlaps; %ld started in contact, %ld "
      "grazing; %ld samples evaluated exactly\n",
      st.cases, st.contacts, st.frees, st.overlaps, st.start_contacts, st.grazes, st.evaluated);
  EXPECT_EQ(st.failures, 0);
}

// The conservative-advancement shortcut of the reference changes nothing: the same cases with
// every sample evaluated (short motions, so that dense sampling stays affordable).
TEST(CollisionRandom, ReferenceShortcutsAgreeWithPlainDenseSampling) {
  Stats st;
  run_random(nav::test::scaled(300) / kSanitizerDivisor, st, 77, /*dense=*/true, /*max_cap=*/40);
  EXPECT_EQ(st.failures, 0);
}

namespace {

CollisionWorld field(const Polygon& robot, const std::vector<Polygon>& obstacles) {
  return nav::collision::make_collision_world(
      robot, expand_all(obstacles, nav::geometry::expansion_radius(robot)));
}

Polygon square(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

const Polygon kRobotSquare = square(-100, -100, 100, 100);

}  // namespace

TEST(CollisionNamed, ParallelEdgeContact) {
  // Robot edge x = 100 parallel to the obstacle edge x = 700 - 500: contact after 100 mm.
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700)});
  const auto r = free_distance_along(w, nav::collision::straight_motion({500, 500, 0}), 1000);
  EXPECT_EQ(r.status, CollisionStatus::contact);
  EXPECT_NEAR(r.progress, 100.0, 1e-9);
  EXPECT_NEAR(r.travel_mm, 100.0, 1e-9);
  EXPECT_EQ(r.contact.world_piece, 0);
  // Backwards: the wall behind is 300 mm away.
  const auto back = free_distance_along(
      w, nav::collision::straight_motion({1100, 500, 0}, /*backward=*/true), 1000);
  EXPECT_NEAR(back.progress, 100.0, 1e-9);
}

TEST(CollisionNamed, VertexOnVertex) {
  // A diamond robot's tip meets a diamond obstacle's tip head on.
  const Polygon diamond{{100, 0}, {0, 100}, {-100, 0}, {0, -100}};
  const auto w = field(diamond, {{{800, 500}, {900, 400}, {1000, 500}, {900, 600}}});
  const auto r = free_distance_along(w, nav::collision::straight_motion({500, 500, 0}), 1000);
  EXPECT_EQ(r.status, CollisionStatus::contact);
  EXPECT_NEAR(r.progress, 200.0, 1e-9);
  EXPECT_NEAR(r.contact.point_mm.x, 800.0, 1e-9);
  EXPECT_NEAR(r.contact.point_mm.y, 500.0, 1e-9);
}

TEST(CollisionNamed, ArcTangentToAnEdgeTouches) {
  // Turning in place, the tip (100, 0) traces a circle of radius 100 that touches the edge
  // y = 600 of a block above (fulcrum at (500, 500)) after a quarter turn: touching stops.
  const Polygon tri{{100, 0}, {-50, 50}, {-50, -50}};
  const auto w = field(tri, {square(450, 600, 550, 700)});
  const auto r =
      free_distance_along(w, nav::collision::turn_in_place_motion({500, 500, 0}, true), kPi);
  EXPECT_EQ(r.status, CollisionStatus::contact);
  EXPECT_NEAR(r.progress, kPi / 2, 1e-6);
  EXPECT_NEAR(r.turn_rad, kPi / 2, 1e-6);
  EXPECT_EQ(r.contact.kind, ContactKind::robot_vertex_on_edge);
  // A micrometre higher it passes.
  const auto w2 = field(tri, {square(450, 600.001, 550, 700)});
  EXPECT_EQ(free_distance_along(w2, nav::collision::turn_in_place_motion({500, 500, 0}, true), kPi)
                .status,
            CollisionStatus::free);
  // Same with the fulcrum on an arc: heading +x, R = 100 puts the centre at (500, 600); the tip
  // (100, 0) circles it at radius sqrt(2) * 100 and is the robot's farthest point from it; an
  // edge at that height above the centre is touched after 3/4 of a half turn.
  const Polygon tri2{{100, 0}, {-20, 20}, {-20, -20}};
  const double rho = std::sqrt(2.0) * 100;
  const auto w3 = field(tri2, {square(300, 600 + rho, 700, 600 + rho + 100)});
  const auto arc = nav::collision::arc_motion({500, 500, 0}, 1.0 / 100);
  const auto r3 = free_distance_along(w3, arc, 1000);
  EXPECT_EQ(r3.status, CollisionStatus::contact);
  EXPECT_NEAR(r3.turn_rad, 3 * kPi / 4, 1e-6);
  const Vec2 tip = nav::geometry::to_world(nav::collision::pose_after(arc, r3.progress), {100, 0});
  EXPECT_NEAR(tip.y, 600 + rho, 1e-9);
}

TEST(CollisionNamed, ZeroSpeedIsStationary) {
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700)});
  const Motion m = nav::collision::motion_from_wheel_speeds({500, 500, 0}, 0, 0, 260);
  EXPECT_EQ(m.kind, Motion::Kind::stationary);
  const auto r = free_distance_along(w, m, 100);
  EXPECT_EQ(r.status, CollisionStatus::stationary);
  EXPECT_EQ(r.progress, 0.0);
  EXPECT_STREQ(to_string(r.status), "stationary");
}

TEST(CollisionNamed, OneWheelStillTurnsAboutThatWheel) {
  const double wheel_base = 260;
  const Motion m = nav::collision::motion_from_wheel_speeds({500, 500, 0}, 0, 200, wheel_base);
  ASSERT_EQ(m.kind, Motion::Kind::arc);
  EXPECT_NEAR(1.0 / m.curvature_per_mm, wheel_base / 2, 1e-12);
  const Vec2 c = nav::collision::rotation_center(m);
  EXPECT_NEAR(c.x, 500, 1e-12);
  EXPECT_NEAR(c.y, 500 + wheel_base / 2, 1e-12);
  // Wall on the right of the robot's path: the robot swings into x = 700 at its front-right
  // corner (100, -100), which circles the left wheel (500, 630) at radius sqrt(100^2 + 230^2).
  const auto w = field(kRobotSquare, {square(700, 0, 900, 1200)});
  const auto r = free_distance_along(w, m, 1000);
  ASSERT_EQ(r.status, CollisionStatus::contact);
  // The corner leaves the centre at atan2(-230, 100) and reaches x = 700 (dx = 200) at
  // -acos(200 / rho).
  const double rho = std::hypot(100.0, 230.0);
  EXPECT_NEAR(r.turn_rad, -std::acos(200.0 / rho) - std::atan2(-230.0, 100.0), 1e-9);
  const Vec2 corner =
      nav::geometry::to_world(nav::collision::pose_after(m, r.progress), {100, -100});
  EXPECT_NEAR(corner.x, 700, 1e-6);
  // Swapped wheels turn the other way about the right wheel.
  const Motion m2 = nav::collision::motion_from_wheel_speeds({500, 500, 0}, 200, 0, wheel_base);
  EXPECT_NEAR(1.0 / m2.curvature_per_mm, -wheel_base / 2, 1e-12);
}

TEST(CollisionNamed, HugeRadiusMatchesStraightLine) {
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700)});
  const auto straight =
      free_distance_along(w, nav::collision::straight_motion({500, 500, 0}), 1000);
  for (double r_mm : {1e6, 1e9, 1e12, -1e9}) {
    const auto arc =
        free_distance_along(w, nav::collision::arc_motion({500, 500, 0}, 1 / r_mm), 1000);
    EXPECT_EQ(arc.status, CollisionStatus::contact) << r_mm;
    // The robot turns by 100 / R on the way, moving its corner by about 100 * 100 / R more.
    EXPECT_NEAR(arc.progress, straight.progress, 2e4 / std::abs(r_mm) + 1e-9) << r_mm;
  }
}

TEST(CollisionNamed, TinyRadiusIsAlmostATurnInPlace) {
  const Polygon tri{{100, 0}, {-50, 50}, {-50, -50}};
  const auto w = field(tri, {square(500, 550, 700, 700)});  // tip reaches y = 550 at 30°
  const auto in_place =
      free_distance_along(w, nav::collision::turn_in_place_motion({500, 500, 0}, true), kPi);
  const auto arc = free_distance_along(w, nav::collision::arc_motion({500, 500, 0}, 1e6), 1.0);
  ASSERT_EQ(arc.status, CollisionStatus::contact);
  EXPECT_NEAR(in_place.turn_rad, kPi / 6, 1e-12);
  EXPECT_NEAR(arc.turn_rad, in_place.turn_rad, 1e-7);
}

TEST(CollisionNamed, StartingInContactMovingAwayIsFreeMovingInIsBlocked) {
  // Robot face x = 100 flush against the wall at x = 700 (fulcrum at x = 600).
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700)});
  const auto back =
      free_distance_along(w, nav::collision::straight_motion({600, 500, 0}, true), 200);
  EXPECT_EQ(back.status, CollisionStatus::free);
  EXPECT_EQ(back.progress, 200);
  EXPECT_FALSE(back.start_overlap);
  const auto in = free_distance_along(w, nav::collision::straight_motion({600, 500, 0}), 200);
  EXPECT_EQ(in.status, CollisionStatus::contact);
  EXPECT_EQ(in.progress, 0);
  // Sliding along the wall keeps touching it: contact (touching counts).
  const auto slide =
      free_distance_along(w, nav::collision::straight_motion({600, 500, kPi / 2}), 200);
  EXPECT_EQ(slide.status, CollisionStatus::contact);
  EXPECT_EQ(slide.progress, 0);
  // Turning in place swings one corner into the wall.
  const auto turn =
      free_distance_along(w, nav::collision::turn_in_place_motion({600, 500, 0}, true), 1);
  EXPECT_EQ(turn.progress, 0);
}

TEST(CollisionNamed, DockedNearerThanTheRadiusIsStillExact) {
  // 5 mm from the wall: well inside the expanded shape (radius 141 mm), free for 5 mm exactly.
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700)});
  const auto r = free_distance_along(w, nav::collision::straight_motion({595, 500, 0}), 200);
  EXPECT_EQ(r.status, CollisionStatus::contact);
  EXPECT_NEAR(r.progress, 5.0, 1e-9);
}

TEST(CollisionNamed, OverlapAllowsBackingOutOnly) {
  // Dead reckoning puts the robot 5 mm into the wall.
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700), square(0, 300, 100, 700)});
  const Pose drifted{605, 500, 0};
  const auto in = free_distance_along(w, nav::collision::straight_motion(drifted), 200);
  EXPECT_EQ(in.status, CollisionStatus::already_overlapping);
  EXPECT_EQ(in.progress, 0);
  EXPECT_TRUE(in.start_overlap);
  EXPECT_EQ(in.contact.world_piece, 0);
  // Backing out: allowed, stopped only by the other wall (x = 100, robot back at 505 - 100).
  const auto out = free_distance_along(w, nav::collision::straight_motion(drifted, true), 1000);
  EXPECT_TRUE(out.start_overlap);
  EXPECT_EQ(out.status, CollisionStatus::contact);
  EXPECT_NEAR(out.progress, 405.0, 1e-9);
  EXPECT_EQ(out.contact.world_piece, 1);
  // Sliding along keeps the depth: allowed.
  const auto slide =
      free_distance_along(w, nav::collision::straight_motion({605, 500, kPi / 2}), 50);
  EXPECT_TRUE(slide.start_overlap);
  EXPECT_EQ(slide.status, CollisionStatus::free);
}

TEST(CollisionNamed, MovingObstacle) {
  const auto w = field(kRobotSquare, {square(1700, 300, 1900, 700)});
  const Polygon opponent = square(900, 400, 1100, 600);
  const nav::collision::MovingObstacle moving[] = {{opponent}};
  nav::collision::QueryOptions opt;
  opt.moving = moving;
  const auto r = free_distance_along(w, nav::collision::straight_motion({500, 500, 0}), 2000, opt);
  EXPECT_EQ(r.status, CollisionStatus::contact);
  EXPECT_NEAR(r.progress, 300.0, 1e-9);
  EXPECT_EQ(r.contact.moving_obstacle, 0);
  EXPECT_EQ(r.contact.world_piece, -1);
  const auto without = free_distance_along(w, nav::collision::straight_motion({500, 500, 0}), 2000);
  EXPECT_NEAR(without.progress, 1100.0, 1e-9);
  EXPECT_TRUE(nav::collision::footprint_touches(w, {850, 500, 0}, moving));
  EXPECT_FALSE(nav::collision::footprint_touches(w, {850, 500, 0}));
}

TEST(CollisionNamed, InvalidInput) {
  const auto w = field(kRobotSquare, {square(700, 300, 900, 700)});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(free_distance_along(w, nav::collision::straight_motion({nan, 0, 0}), 10).status,
            CollisionStatus::invalid_motion);
  EXPECT_EQ(free_distance_along(w, nav::collision::straight_motion({0, 0, 0}), -1).status,
            CollisionStatus::invalid_motion);
}

TEST(CollisionNamed, PoseAfterFollowsTheWheels) {
  // Integrate the wheel kinematics in small steps and compare with the closed form.
  const double wheel_base = 260, vl = 130, vr = 410, t_s = 1.7;
  const Motion m = nav::collision::motion_from_wheel_speeds({100, 200, 0.3}, vl, vr, wheel_base);
  Pose p{100, 200, 0.3};
  const int steps = 200000;
  const double dt = t_s / steps;
  for (int i = 0; i < steps; ++i) {
    const double v = 0.5 * (vl + vr), w = (vr - vl) / wheel_base;
    const double mid = p.theta_rad + 0.5 * w * dt;
    p.x_mm += v * dt * std::cos(mid);
    p.y_mm += v * dt * std::sin(mid);
    p.theta_rad += w * dt;
  }
  const Pose q =
      nav::collision::pose_after(m, nav::collision::progress_per_s(vl, vr, wheel_base) * t_s);
  EXPECT_NEAR(p.x_mm, q.x_mm, 1e-6);
  EXPECT_NEAR(p.y_mm, q.y_mm, 1e-6);
  EXPECT_NEAR(p.theta_rad, q.theta_rad, 1e-9);
}

// The cheap sine-cosine pair (fdlibm's kernels after a reduction by multiples of pi/2) against
// libm, near 0, within the kernels' range, at the quadrant boundaries and up to 1e5 rad.
TEST(CollisionMotion, SinCosAgreesWithLibm) {
  Rng rng(5);
  double worst = 0;
  for (int i = 0; i < 300000; ++i) {
    const int k = uniform_int(rng, -64, 64);
    const double x = i % 6 == 0   ? uniform(rng, -10, 10)
                     : i % 6 == 1 ? uniform(rng, -1e-6, 1e-6)
                     : i % 6 == 2 ? uniform(rng, -kPi / 4, kPi / 4)
                     : i % 6 == 3 ? (k + 0.5) * kPi / 2 + uniform(rng, -1e-9, 1e-9)
                     : i % 6 == 4 ? uniform(rng, -1e5, 1e5)
                                  : uniform(rng, -2e5, 2e5);
    double s = 0, c = 0;
    nav::collision::sin_cos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
  }
  EXPECT_LE(worst, 2.3e-16);  // within two ulp of values up to 1
  double s = 0, c = 0;
  nav::collision::sin_cos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  nav::collision::sin_cos(std::nan(""), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

// pose_after from the start heading's (cos, sin) against the plain closed form, on the motions
// of the random collision cases and on the controller's (wheel speeds, up to 5 m of progress).
TEST(CollisionMotion, PoseAfterFromTheStartHeadingMatchesTheClosedForm) {
  Rng rng(11);
  double worst_mm = 0, worst_rad = 0;
  for (int i = 0; i < 100000; ++i) {
    const Pose start{uniform(rng, -100, 3100), uniform(rng, -100, 2100), uniform(rng, -7, 7)};
    double progress = 0;
    Motion m = random_motion(rng, start, 260, &progress);
    if (i % 2 == 0) {
      m = nav::collision::motion_from_wheel_speeds(start, uniform(rng, -800, 800),
                                                   uniform(rng, -800, 800), 260);
      progress = uniform(rng, 0, i % 3 == 0 ? 5000 : 300);
    }
    const Pose a = nav::collision::pose_after(m, progress);
    const Pose b = nav::collision::pose_after(
        m, progress, {std::cos(start.theta_rad), std::sin(start.theta_rad)});
    worst_mm = std::max({worst_mm, std::abs(a.x_mm - b.x_mm), std::abs(a.y_mm - b.y_mm)});
    worst_rad = std::max(worst_rad, std::abs(a.theta_rad - b.theta_rad));
  }
  EXPECT_LE(worst_mm, 1e-9);
  EXPECT_EQ(worst_rad, 0.0);  // the heading is the same sum
}

TEST(CollisionBundle, EurobotWorldFromBundle) {
  const auto& b = bundle_for("eurobot.yaml");
  const auto w = nav::collision::make_collision_world(b, "default");
  EXPECT_EQ(w.robot.size(), 4u);
  EXPECT_EQ(w.pieces.size(), b.find_shape("default")->pieces.size());
  // From the start goal (400, 500) straight ahead along y = 500 the first thing in the way is
  // the wall_middle block (x 1450..1550, y 0..300)? No: it is below; the robot reaches the
  // right border: x = 3000 - 140.
  const auto r = free_distance_along(w, nav::collision::straight_motion({400, 500, 0}), 5000);
  EXPECT_EQ(r.status, CollisionStatus::contact);
  const Polygon robot = robot_at(
      w, nav::collision::pose_after(nav::collision::straight_motion({400, 500, 0}), r.progress));
  EXPECT_TRUE(nav::collision::footprint_touches(
      w, nav::collision::pose_after(nav::collision::straight_motion({400, 500, 0}), r.progress)));
  EXPECT_FALSE(nav::collision::footprint_touches(
      w, nav::collision::pose_after(nav::collision::straight_motion({400, 500, 0}),
                                    r.progress - 1e-6)));
  EXPECT_THROW(nav::collision::make_collision_world(b, "no_such_shape"), nav::Error);
}

// ---- The dynamic window's commands against the same reference (the dwa issue's property):
// every command a controller cycle chooses is admissible by dense sampling, i.e. its arc is
// free for one cycle and braking on the same curvature.
#include "nav/dwa/controller.hpp"

namespace {
struct DistanceField final : nav::dwa::NavigationField {
  Vec2 goal;
  double value_mm(Vec2 p) const override { return nav::geometry::distance(p, goal); }
  double resolution_mm() const override { return 10.0; }
};
}  // namespace

TEST(DwaCommands, AreAdmissibleByTheDenseReference) {
  const nav::map::Bundle& b = bundle_for("eurobot.yaml");
  const CollisionWorld w = nav::collision::make_collision_world(b, "default");
  const Reference ref{&w, world_polygons(w)};
  const nav::map::Robot& robot = b.map.robot;
  const nav::dwa::RobotLimits limits{robot.wheel_base_mm,
                                     {robot.max_wheel_speed_mm_s, robot.max_wheel_accel_mm_s2},
                                     robot.cycle_s};
  Rng rng(77);
  const int cycles = nav::test::scaled(5000) / kSanitizerDivisor;
  int checked = 0, moving = 0;
  for (int i = 0; i < cycles; ++i) {
    nav::dwa::ControllerParams params;
    params.ranking = i % 2 == 0 ? nav::dwa::Ranking::dwa : nav::dwa::Ranking::gdwa_rhc;
    params.sampler.kind = static_cast<nav::dwa::SamplerKind>(i % 4);
    params.sampler.resolution = 11;
    params.sampler.seed = static_cast<std::uint64_t>(i);
    params.no_reverse = i % 7 == 0;
    nav::dwa::Controller c(w, limits, params);
    // A free pose (fulcrum outside every expanded piece), random heading and wheel speeds.
    Pose pose;
    for (;;) {
      pose = {uniform(rng, 0, 3000), uniform(rng, 0, 2000), uniform(rng, -3.14, 3.14)};
      bool clear = true;
      for (const auto& e : b.find_shape("default")->pieces) {
        clear = clear && !nav::geometry::inside_expanded(e.expanded, pose.position());
      }
      if (clear) break;
    }
    nav::dwa::CycleInput in;
    in.pose = pose;
    in.measured = {uniform(rng, -800, 800), uniform(rng, -800, 800)};
    in.target = {uniform(rng, 0, 3000), uniform(rng, 0, 2000)};
    DistanceField field;
    field.goal = in.target;
    in.field = &field;
    const nav::dwa::CycleResult r = c.cycle(in);
    // The plain reference arithmetic examines the same samples with the same checks and ranks
    // them the same to within rounding (a different choice only between tied scores).
    nav::dwa::ControllerParams plain_params = params;
    plain_params.fast_paths = false;
    nav::dwa::Controller plain(w, limits, plain_params);
    const nav::dwa::CycleResult rp = plain.cycle(in);
    ASSERT_EQ(c.samples().size(), plain.samples().size()) << "cycle " << i;
    EXPECT_EQ(r.status, rp.status) << "cycle " << i;
    EXPECT_EQ(r.stats.checks, rp.stats.checks) << "cycle " << i;
    for (std::size_t k = 0; k < c.samples().size(); ++k) {
      const nav::dwa::Sample &f = c.samples()[k], &p = plain.samples()[k];
      const bool same_score =
          std::isinf(f.score) ? f.score == p.score : std::abs(f.score - p.score) <= 1e-9;
      ASSERT_TRUE(f.speeds == p.speeds && f.admissible == p.admissible &&
                  f.free_progress == p.free_progress && same_score)
          << "cycle " << i << " sample " << k << ": score " << f.score << " vs " << p.score;
    }
    if (r.chosen != rp.chosen) {
      ASSERT_TRUE(r.chosen >= 0 && rp.chosen >= 0) << "cycle " << i;
      EXPECT_NEAR(c.samples()[static_cast<std::size_t>(r.chosen)].score,
                  c.samples()[static_cast<std::size_t>(rp.chosen)].score, 1e-9)
          << "cycle " << i;
    }
    const nav::dwa::WheelSpeeds v = r.command;
    if (r.chosen < 0) continue;  // braking: no admissible sample was claimed
    const Motion m = nav::collision::motion_from_wheel_speeds(pose, v.left_mm_s, v.right_mm_s,
                                                              limits.wheel_base_mm);
    if (m.kind == Motion::Kind::stationary) continue;
    const double rate =
        nav::collision::progress_per_s(v.left_mm_s, v.right_mm_s, limits.wheel_base_mm);
    const double required =
        nav::dwa::required_progress(v, rate, limits.cycle_s, limits.wheels.max_accel_mm_s2);
    const CollisionResult answer = free_distance_along(w, m, required);
    const Bracket br = reference_bracket(ref, m, required, answer, false);
    ++checked;
    ++moving;
    EXPECT_TRUE(br.first_colliding < 0 || br.first_colliding >= required - 1e-6)
        << "cycle " << i << ": command " << v.left_mm_s << "," << v.right_mm_s << " needs "
        << required << " but the reference collides at " << br.first_colliding;
    if (params.no_reverse) {
      EXPECT_GE(v.left_mm_s + v.right_mm_s, -1e-9);
    }
  }
  std::printf(
      "dwa commands checked against the reference: %d of %d cycles (the rest braked "
      "or stood still)\n",
      checked, cycles);
  EXPECT_GT(moving, cycles / 4);  // random states brake often: too fast for where they are
}

// footprint_clearance_mm against the exact reference: 0 exactly when the polygons meet (CGAL's
// predicate), else the least boundary distance, capped at its up_to (random robots, random
// convex fields, poses near and inside the pieces).
TEST(CollisionRandom, FootprintClearanceAgreesWithTheReference) {
  Rng rng(4242);
  int meets = 0, near = 0, capped = 0;
  for (int scene = 0; scene < 60; ++scene) {
    const Polygon robot = random_robot(rng);
    std::vector<Polygon> pieces;
    const int n = uniform_int(rng, 1, 12);
    for (int i = 0; i < n; ++i) {
      pieces.push_back(
          random_convex(rng, {uniform(rng, 0, 1000), uniform(rng, 0, 1000)}, uniform(rng, 5, 200)));
    }
    const CollisionWorld w = nav::collision::make_collision_world(
        robot, expand_all(pieces, nav::geometry::expansion_radius(robot)));
    const std::vector<Polygon> ref = world_polygons(w);
    for (int c = 0; c < 100; ++c) {
      const Pose pose{uniform(rng, -100, 1100), uniform(rng, -100, 1100), uniform(rng, -kPi, kPi)};
      const double up_to = uniform(rng, 1, 300);
      const Polygon at = robot_at(w, pose);
      double expected = up_to;
      bool meet = false;
      for (const Polygon& o : ref) {
        meet = meet || exact_meet(at, o);
        expected = std::min(expected, boundary_distance(at, o));
      }
      if (meet) expected = 0.0;
      meets += meet;
      capped += !meet && expected == up_to;
      near += !meet && expected < up_to;
      const double got = nav::collision::footprint_clearance_mm(w, pose, up_to);
      ASSERT_NEAR(got, expected, 1e-6) << "scene " << scene << " case " << c;
    }
  }
  std::printf("%d meeting, %d nearer than the cap, %d capped\n", meets, near, capped);
  EXPECT_GT(meets, 100);
  EXPECT_GT(near, 100);
}
