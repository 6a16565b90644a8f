#include "nav/map/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "nav/geometry/box.hpp"

namespace nav::map {
namespace {

using geometry::Polygon;
using geometry::Vec2;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string point(Vec2 p) { return "(" + num(p.x) + ", " + num(p.y) + ")"; }

// A polygon as it would be written in a map, so the message can be pasted in.
std::string polygon_text(const Polygon& p) {
  std::string out = "[";
  for (std::size_t i = 0; i < p.size(); ++i) {
    out += (i == 0 ? "[" : ", [") + num(p[i].x) + ", " + num(p[i].y) + "]";
  }
  return out + "]";
}

std::string image_text(const Obstacle& image) {
  if (image.circle) {
    return "a circle of radius " + num(image.circle->radius_mm) + " mm at " +
           point(image.circle->center);
  }
  return "a polygon " + polygon_text(image.polygon);
}

// Two polygons whose vertices match within the tolerance have bounding boxes that do too; the
// cheap test spares the cyclic comparison for obstacles that are nowhere near each other.
bool boxes_close(const geometry::Box& a, const geometry::Box& b) {
  return std::abs(a.min.x - b.min.x) <= kSymmetryTolerance_mm &&
         std::abs(a.min.y - b.min.y) <= kSymmetryTolerance_mm &&
         std::abs(a.max.x - b.max.x) <= kSymmetryTolerance_mm &&
         std::abs(a.max.y - b.max.y) <= kSymmetryTolerance_mm;
}

}  // namespace

double cyclic_vertex_distance_mm(const Polygon& a, const Polygon& b) {
  const std::size_t n = a.size();
  if (n != b.size() || n == 0) return kInfinity;
  double best = kInfinity;
  for (std::size_t shift = 0; shift < n; ++shift) {
    double worst = 0.0;
    for (std::size_t i = 0; i < n && worst < best; ++i) {
      worst = std::max(worst, geometry::distance(a[i], b[(i + shift) % n]));
    }
    best = std::min(best, worst);
  }
  return best;
}

Obstacle mirror_obstacle(const Obstacle& obstacle, const Symmetry& symmetry) {
  Obstacle image = obstacle;
  for (Vec2& v : image.polygon) v = symmetry.mirror(v);
  // A reflection turns a counter-clockwise polygon clockwise.
  std::reverse(image.polygon.begin(), image.polygon.end());
  if (image.circle) image.circle->center = symmetry.mirror(image.circle->center);
  return image;
}

double mirror_mismatch_mm(const Obstacle& image, const Obstacle& candidate) {
  if (image.circle.has_value() != candidate.circle.has_value()) return kInfinity;
  if (image.circle) {
    return std::max(geometry::distance(image.circle->center, candidate.circle->center),
                    std::abs(image.circle->radius_mm - candidate.circle->radius_mm));
  }
  return cyclic_vertex_distance_mm(image.polygon, candidate.polygon);
}

const Goal* find_mirror_goal(const Map& map, const Goal& goal) {
  if (!map.symmetry) return nullptr;
  const geometry::Pose image = map.symmetry->mirror(goal.pose);
  for (const Goal& g : map.goals) {
    const double turn = std::remainder(g.pose.theta_rad - image.theta_rad, 2.0 * std::numbers::pi);
    if (geometry::distance(g.pose.position(), image.position()) <= kSymmetryTolerance_mm &&
        std::abs(turn) <= kMirrorGoalHeadingTolerance_rad) {
      return &g;
    }
  }
  return nullptr;
}

SymmetryCheck check_symmetry(const Map& map) {
  SymmetryCheck out;
  if (!map.symmetry) return out;
  const Symmetry& symmetry = *map.symmetry;
  const std::vector<Obstacle>& obstacles = map.obstacles;
  const int n = static_cast<int>(obstacles.size());

  std::vector<Obstacle> images;
  std::vector<geometry::Box> image_boxes, boxes;
  std::vector<bool> listed;
  for (const Obstacle& o : obstacles) {
    images.push_back(mirror_obstacle(o, symmetry));
    image_boxes.push_back(geometry::bounding_box(images.back().polygon));
    boxes.push_back(geometry::bounding_box(o.polygon));
    listed.push_back(symmetry.is_one_sided(o.name));
  }
  const auto matches = [&](int i, int j) {
    if (listed[static_cast<std::size_t>(j)]) return false;
    const Obstacle& image = images[static_cast<std::size_t>(i)];
    // A circle's circumscribed polygon need not mirror onto the other's: compare the discs.
    if (!image.circle && !boxes_close(image_boxes[static_cast<std::size_t>(i)],
                                      boxes[static_cast<std::size_t>(j)])) {
      return false;
    }
    return mirror_mismatch_mm(image, obstacles[static_cast<std::size_t>(j)]) <=
           kSymmetryTolerance_mm;
  };

  std::vector<int> partner(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    if (listed[static_cast<std::size_t>(i)] || partner[static_cast<std::size_t>(i)] >= 0) continue;
    if (matches(i, i)) {
      partner[static_cast<std::size_t>(i)] = i;
      out.on_axis.push_back(i);
      continue;
    }
    // Prefer an obstacle not paired yet; an already paired one matches only when two obstacles
    // are copies of each other (allowed, but it makes no new pair).
    int found = -1;
    for (int pass = 0; pass < 2 && found < 0; ++pass) {
      for (int j = 0; j < n && found < 0; ++j) {
        const bool free = partner[static_cast<std::size_t>(j)] < 0;
        if (j != i && free == (pass == 0) && matches(i, j)) found = j;
      }
    }
    if (found >= 0) {
      if (partner[static_cast<std::size_t>(found)] < 0) {
        partner[static_cast<std::size_t>(found)] = i;
        out.pairs.emplace_back(i, found);
      }
      partner[static_cast<std::size_t>(i)] = found;
      continue;
    }

    const Obstacle& o = obstacles[static_cast<std::size_t>(i)];
    const Obstacle& image = images[static_cast<std::size_t>(i)];
    std::ostringstream msg;
    msg << "obstacle '" << o.name << "' has no mirror image across " << to_string(symmetry.axis)
        << " = " << num(symmetry.at_mm) << " mm: expected " << image_text(image);
    // The nearest obstacle of the same kind, when it is a near miss: usually a typo.
    int nearest = -1;
    double nearest_mm = kInfinity;
    for (int j = 0; j < n; ++j) {
      const double d = mirror_mismatch_mm(image, obstacles[static_cast<std::size_t>(j)]);
      if (d < nearest_mm) {
        nearest = j;
        nearest_mm = d;
      }
    }
    if (nearest >= 0 && listed[static_cast<std::size_t>(nearest)] &&
        nearest_mm <= kSymmetryTolerance_mm) {
      const std::string& other = obstacles[static_cast<std::size_t>(nearest)].name;
      msg << "; '" << other << "' is its mirror image but is listed in symmetry.one_sided: take '"
          << other << "' off the list, or list '" << o.name << "' too";
    } else {
      if (nearest >= 0 && nearest_mm < kSymmetryNearMiss_mm) {
        msg << "; the nearest, '" << obstacles[static_cast<std::size_t>(nearest)].name << "', is "
            << std::fixed << std::setprecision(2) << nearest_mm << " mm off (at most "
            << num(kSymmetryTolerance_mm) << " mm)";
      }
      msg << "; if it stands on one side only, add '" << o.name << "' to symmetry.one_sided";
    }
    out.unmatched = i;
    out.problem = msg.str();
    return out;
  }
  return out;
}

}  // namespace nav::map
