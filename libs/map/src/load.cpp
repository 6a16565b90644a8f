#include "nav/map/load.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>

#include "nav/geometry/exact.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/map/symmetry.hpp"
#include "nav/yamlio/reader.hpp"

namespace nav::map {
namespace {

using geometry::Polygon;
using geometry::Vec2;

// Polygons smaller than this are slivers that no robot can meet meaningfully; they are almost
// always a typo in a coordinate.
constexpr double kMinPolygonArea_mm2 = 1.0;

std::string fmt_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fmt_point(Vec2 p) {
  std::ostringstream s;
  s << '(' << p.x << ", " << p.y << ')';
  return s.str();
}

using yamlio::Reader;

// A simple polygon, validated and returned counter-clockwise.
Polygon read_polygon(const Reader& r, const YAML::Node& node, const std::string& what,
                     const YAML::Node* owner) {
  if (!node.IsSequence()) {
    r.fail(r.at(node, owner), what + " must be a list of points [[x_mm, y_mm], ...]");
  }
  if (node.size() < 3) {
    r.fail(node,
           what + " has " + std::to_string(node.size()) + " vertices: a polygon needs at least 3");
  }
  Polygon p;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const Vec2 v = r.point(node[i], what + " vertex " + std::to_string(i + 1), &node);
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (p[j] == v) {
        r.fail(node[i], what + " vertex " + std::to_string(i + 1) + " repeats vertex " +
                            std::to_string(j + 1) + " " + fmt_point(v) +
                            ": a simple polygon visits each point once");
      }
    }
    p.push_back(v);
  }
  if (geometry::exact::all_collinear(p)) {
    r.fail(node, what + " has zero area: all its " + std::to_string(p.size()) +
                     " vertices lie on one line");
  }
  if (!geometry::exact::is_simple(p)) {
    std::string detail;
    if (const auto edges = geometry::exact::first_edge_contact(p)) {
      const auto edge_name = [&](int e) {
        return "edge " + std::to_string(e + 1) + "-" + std::to_string((e + 1) % p.size() + 1);
      };
      detail = ": " + edge_name(edges->first) + " meets " + edge_name(edges->second);
    }
    r.fail(node, what + " is self-intersecting" + detail +
                     " (vertices are numbered from 1); expected a simple polygon");
  }
  const double a = geometry::area(p);
  if (a < kMinPolygonArea_mm2) {
    r.fail(node, what + " has an area of " + fmt_number(a) + " mm^2: expected at least " +
                     fmt_number(kMinPolygonArea_mm2) + " mm^2 (a degenerate sliver)");
  }
  geometry::make_counter_clockwise(p);
  return p;
}

Table read_table(Reader& r, const Reader::Entry& e) {
  const auto entries = r.mapping(e.value, "table", {"width_mm", "height_mm"}, &e.key);
  Table t;
  t.width_mm =
      r.positive(r.require(entries, "width_mm", "table", e.key, "the table length in mm").value,
                 "table.width_mm", &e.key);
  t.height_mm =
      r.positive(r.require(entries, "height_mm", "table", e.key, "the table width in mm").value,
                 "table.height_mm", &e.key);
  return t;
}

Robot read_robot(Reader& r, const Reader::Entry& e) {
  const auto entries = r.mapping(
      e.value, "robot",
      {"wheel_base_mm", "max_wheel_speed_mm_s", "max_wheel_accel_mm_s2", "cycle_s", "shapes"},
      &e.key);
  Robot robot;
  const auto positive = [&](const char* key, const char* expected) {
    const Reader::Entry& k = r.require(entries, key, "robot", e.key, expected);
    return r.positive(k.value, std::string("robot.") + key, &k.key);
  };
  robot.wheel_base_mm = positive("wheel_base_mm", "the distance between the wheels in mm");
  robot.max_wheel_speed_mm_s = positive("max_wheel_speed_mm_s", "the wheel speed limit in mm/s");
  robot.max_wheel_accel_mm_s2 =
      positive("max_wheel_accel_mm_s2", "the wheel acceleration limit in mm/s^2");
  robot.cycle_s = positive("cycle_s", "the control period in seconds");

  const Reader::Entry& shapes =
      r.require(entries, "shapes", "robot", e.key, "a mapping of shape names to polygons");
  for (const Reader::Entry& s : r.mapping(shapes.value, "robot.shapes", {}, &shapes.key)) {
    RobotShape shape;
    shape.name = s.key.Scalar();
    const std::string what = "robot shape '" + shape.name + "'";
    shape.polygon = read_polygon(r, s.value, what, &s.key);
    if (geometry::locate(shape.polygon, {0.0, 0.0}) == geometry::Side::outside) {
      r.fail(s.value, what +
                          " does not contain the fulcrum (0, 0): the robot frame's origin is the "
                          "middle of the wheel axis and must lie inside the shape");
    }
    robot.shapes.push_back(std::move(shape));
  }
  if (robot.find_shape("default") == nullptr) {
    r.fail(shapes.key,
           "robot.shapes has no 'default' shape: expected the shape the robot starts with");
  }
  return robot;
}

bool inside_table(const Table& t, Vec2 p) {
  return p.x >= 0.0 && p.x <= t.width_mm && p.y >= 0.0 && p.y <= t.height_mm;
}

std::string table_text(const Table& t) {
  return "[0, " + fmt_number(t.width_mm) + "] x [0, " + fmt_number(t.height_mm) + "] mm";
}

Obstacle read_obstacle(Reader& r, const YAML::Node& node, std::size_t index, const Table& table,
                       const YAML::Node& list) {
  const std::string what = "obstacle " + std::to_string(index + 1);
  const auto entries = r.mapping(node, what, {"name", "polygon", "circle"}, &list);
  Obstacle o;
  o.where = r.at(node);
  const Reader::Entry& name = r.require(entries, "name", what, node, "a unique name");
  o.name = r.string(name.value, what + " name", &name.key);
  const std::string named = "obstacle '" + o.name + "'";
  const Reader::Entry* polygon = Reader::find(entries, "polygon");
  const Reader::Entry* circle = Reader::find(entries, "circle");
  if ((polygon == nullptr) == (circle == nullptr)) {
    r.fail(node, named + " must have exactly one of 'polygon' or 'circle'");
  }
  if (polygon != nullptr) {
    o.polygon = read_polygon(r, polygon->value, named + " polygon", &polygon->key);
    for (std::size_t i = 0; i < o.polygon.size(); ++i) {
      if (!inside_table(table, o.polygon[i])) {
        r.fail(polygon->value, named + " reaches outside the table: vertex " +
                                   fmt_point(o.polygon[i]) + " is not in " + table_text(table));
      }
    }
    return o;
  }
  const auto c =
      r.mapping(circle->value, named + " circle", {"center", "radius_mm", "sides"}, &circle->key);
  Circle disc;
  disc.center =
      r.point(r.require(c, "center", named + " circle", circle->value, "[x_mm, y_mm]").value,
              named + " circle center", &circle->value);
  const Reader::Entry& radius =
      r.require(c, "radius_mm", named + " circle", circle->value, "the radius in mm");
  disc.radius_mm = r.positive(radius.value, named + " circle radius_mm", &radius.key);
  if (const Reader::Entry* sides = Reader::find(c, "sides")) {
    disc.sides = r.integer(sides->value, named + " circle sides", 3, 4096);
  } else {
    disc.sides = circle_sides_for_overshoot(disc.radius_mm);
  }
  const Vec2 lo = disc.center - Vec2{disc.radius_mm, disc.radius_mm};
  const Vec2 hi = disc.center + Vec2{disc.radius_mm, disc.radius_mm};
  if (!inside_table(table, lo) || !inside_table(table, hi)) {
    r.fail(circle->value, named + " reaches outside the table: the circle at " +
                              fmt_point(disc.center) + " with radius " +
                              fmt_number(disc.radius_mm) + " mm is not within " +
                              table_text(table));
  }
  o.polygon = circumscribed_circle_polygon(disc);
  o.circle = disc;
  return o;
}

std::vector<Goal> read_goals(Reader& r, const Reader::Entry& e, const Map& m) {
  std::vector<Goal> goals;
  for (const Reader::Entry& g : r.mapping(e.value, "goals", {}, &e.key)) {
    Goal goal;
    goal.name = g.key.Scalar();
    const std::string what = "goal '" + goal.name + "'";
    const auto v = r.numbers(g.value, 3, what, "a pose [x_mm, y_mm, theta_deg]", &g.key);
    goal.pose = {v[0], v[1], v[2] * std::numbers::pi / 180.0};
    const Vec2 p = goal.pose.position();
    if (!inside_table(m.table, p)) {
      r.fail(g.value, what + " at " + fmt_point(p) + " is off the table " + table_text(m.table));
    }
    for (const Obstacle& o : m.obstacles) {
      if (geometry::locate(o.polygon, p) != geometry::Side::outside) {
        r.fail(g.value, what + " at " + fmt_point(p) + " is inside obstacle '" + o.name +
                            "': expected a pose the robot's fulcrum can reach");
      }
    }
    goals.push_back(goal);
  }
  return goals;
}

Symmetry read_symmetry(Reader& r, const Reader::Entry& e, const Map& m) {
  const auto entries = r.mapping(e.value, "symmetry", {"axis", "at_mm", "one_sided"}, &e.key);
  Symmetry s;
  const Reader::Entry& axis =
      r.require(entries, "axis", "symmetry", e.key,
                "x (the halves mirror across a line x = at_mm) or y (across y = at_mm)");
  s.axis =
      r.word(axis.value, "symmetry.axis", {"x", "y"}) == "x" ? SymmetryAxis::x : SymmetryAxis::y;
  const Reader::Entry& at =
      r.require(entries, "at_mm", "symmetry", e.key, "the mirror line's position in mm");
  s.at_mm = r.number(at.value, "symmetry.at_mm", &at.key);
  const double extent = s.axis == SymmetryAxis::x ? m.table.width_mm : m.table.height_mm;
  if (!(s.at_mm > 0.0 && s.at_mm < extent)) {
    r.fail(at.value, "symmetry.at_mm is " + fmt_number(s.at_mm) + ": the mirror line must cross " +
                         "the table, strictly between 0 and " + fmt_number(extent) + " along " +
                         to_string(s.axis));
  }
  if (const Reader::Entry* one_sided = Reader::find(entries, "one_sided")) {
    const YAML::Node& list = one_sided->value;
    if (!list.IsSequence() && !list.IsNull()) {
      r.fail(r.at(list, &one_sided->key),
             "symmetry.one_sided must be a list of obstacle names [name, ...]");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = r.string(list[i], "symmetry.one_sided entry", &list);
      const bool known = std::any_of(m.obstacles.begin(), m.obstacles.end(),
                                     [&](const Obstacle& o) { return o.name == name; });
      if (!known) {
        r.fail(list[i], "symmetry.one_sided names '" + name +
                            "', which is not an obstacle of the map: expected obstacle names");
      }
      if (s.is_one_sided(name)) {
        r.fail(list[i], "symmetry.one_sided lists '" + name + "' twice");
      }
      s.one_sided.push_back(name);
    }
  }
  return s;
}

Map read_map(Reader& r, const YAML::Node& root) {
  if (root.IsNull()) {
    r.fail(SourceLocation{r.at(root).file, 1, 1},
           std::string("the map file is empty: expected a mapping that starts with 'format: ") +
               kMapFormat + "'");
  }
  if (!root.IsMap()) {
    r.fail(root, std::string("a map file must be a YAML mapping that starts with 'format: ") +
                     kMapFormat + "'");
  }
  const auto entries =
      r.mapping(root, "the map",
                {"format", "name", "table", "robot", "obstacles", "goals", "symmetry"}, nullptr);
  // The format is checked first: a file of another version should say so, not fail on keys.
  const Reader::Entry& format =
      r.require(entries, "format", "the map", root, std::string("'format: ") + kMapFormat + "'");
  if (!format.value.IsScalar() || format.value.Scalar() != kMapFormat) {
    r.fail(r.at(format.value, &format.key), "unsupported format '" + Reader::text_of(format.value) +
                                                "': this tool reads '" + kMapFormat + "'");
  }
  Map m;
  const Reader::Entry& name = r.require(entries, "name", "the map", root, "the map's name");
  m.name = r.string(name.value, "name", &name.key);
  m.table = read_table(
      r, r.require(entries, "table", "the map", root, "table: {width_mm: W, height_mm: H}"));
  m.robot = read_robot(r, r.require(entries, "robot", "the map", root, "the robot's description"));
  if (const Reader::Entry* obstacles = Reader::find(entries, "obstacles")) {
    if (!obstacles->value.IsSequence() && !obstacles->value.IsNull()) {
      r.fail(obstacles->value, "obstacles must be a list of {name, polygon} or {name, circle}");
    }
    for (std::size_t i = 0; i < obstacles->value.size(); ++i) {
      Obstacle o = read_obstacle(r, obstacles->value[i], i, m.table, obstacles->value);
      for (const Obstacle& other : m.obstacles) {
        if (other.name == o.name) {
          r.fail(o.where, "duplicate obstacle name '" + o.name + "' (first at line " +
                              std::to_string(other.where.line) + ")");
        }
      }
      m.obstacles.push_back(std::move(o));
    }
  }
  if (const Reader::Entry* goals = Reader::find(entries, "goals")) {
    m.goals = read_goals(r, *goals, m);
  }
  if (const Reader::Entry* symmetry = Reader::find(entries, "symmetry")) {
    m.symmetry = read_symmetry(r, *symmetry, m);
    const SymmetryCheck check = check_symmetry(m);
    if (!check.holds()) {
      r.fail(m.obstacles[static_cast<std::size_t>(*check.unmatched)].where, check.problem);
    }
  }
  return m;
}

}  // namespace

Map load_map_string(const std::string& yaml_text, const std::string& file_name) {
  Reader reader(file_name);
  const YAML::Node root = yamlio::parse(yaml_text, file_name);
  try {
    return read_map(reader, root);
  } catch (const YAML::Exception& e) {
    // Checks above test node types before converting, so this is a bug guard, not a path.
    reader.fail(
        SourceLocation{file_name, std::max(1, e.mark.line + 1), std::max(1, e.mark.column + 1)},
        "could not read the map (" + e.msg + ")");
  }
}

Map load_map_file(const std::string& path) {
  return load_map_string(yamlio::read_file(path), path);
}

}  // namespace nav::map
