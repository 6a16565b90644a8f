#include "nav/map/build.hpp"

#include "nav/core/error.hpp"
#include "nav/geometry/decompose.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/map/digest.hpp"

namespace nav::map {

Bundle build_bundle(const Map& map, const std::string& source_path, const std::string& source_bytes,
                    const BuildOptions& options) {
  const auto method = geometry::parse_decomposition_method(options.parameters.decomposition);
  if (!method) {
    throw Error("unknown decomposition method '" + options.parameters.decomposition +
                "': expected keil-snoeyink, cgal-optimal or hertel-mehlhorn");
  }
  Bundle b;
  b.tool_version = NAV_VERSION;
  b.source_map_path = source_path;
  b.source_map_sha256 = sha256_hex(source_bytes);
  b.parameters = options.parameters;
  b.map = map;

  for (const Obstacle& o : map.obstacles) {
    b.obstacles.push_back(
        {o.name, false, o.polygon, geometry::decompose_convex(o.polygon, *method)});
  }
  static const char* kBorderNames[4] = {"border_bottom", "border_right", "border_top",
                                        "border_left"};
  const auto borders = geometry::table_border_obstacles(map.table.width_mm, map.table.height_mm,
                                                        options.parameters.border_thickness_mm);
  for (int i = 0; i < 4; ++i) {
    b.obstacles.push_back({kBorderNames[i],
                           true,
                           borders[static_cast<std::size_t>(i)],
                           {borders[static_cast<std::size_t>(i)]}});
  }

  for (const RobotShape& shape : map.robot.shapes) {
    ShapeGeometry s;
    s.shape = shape.name;
    s.radius_mm = geometry::expansion_radius(shape.polygon);
    for (std::size_t oi = 0; oi < b.obstacles.size(); ++oi) {
      const auto& pieces = b.obstacles[oi].pieces;
      for (std::size_t pi = 0; pi < pieces.size(); ++pi) {
        s.pieces.push_back(
            {static_cast<int>(oi), static_cast<int>(pi),
             geometry::expand(pieces[pi], s.radius_mm, options.parameters.max_overshoot_mm)});
      }
    }
    b.shapes.push_back(std::move(s));
  }
  return b;
}

}  // namespace nav::map
