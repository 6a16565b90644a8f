// The layer table, bottom to top. A new layer: write `int draw_x(Canvas&, const Scene&,
// const Style&)` (in its own layers_<area>.cpp), declare it in layers.hpp, add one row here.
// Style: stroke colour, line width px, fill colour (alpha 0: none), dash px.

#include "layers.hpp"

namespace nav::render {

const std::vector<Layer>& layer_registry() {
  static const std::vector<Layer> table = {
      {.name = "obstacles",
       .legend = "obstacles",
       .description = "the map's obstacles, filled (a circle as its circumscribed polygon)",
       .style = {rgb(0x2b3038), 1.0, rgb(0x566070), {}},
       .swatch = Swatch::area,
       .in_default = true,
       .draw = draw_obstacles},
      {.name = "pieces",
       .legend = "convex pieces",
       .description = "outline of every convex piece of the obstacles (dashed)",
       .style = {rgb(0xf4d35e), 1.1, {}, {4.0, 3.0}},
       .swatch = Swatch::line,
       .in_default = true,
       .draw = draw_pieces},
      {.name = "boxes",
       .legend = "bounding boxes",
       .description = "bounding box of every expanded piece (collision check step 1)",
       .style = {rgb(0x8d99ae), 0.8, {}, {1.5, 2.5}},
       .swatch = Swatch::line,
       .in_default = false,
       .draw = draw_boxes},
      {.name = "circumscribed",
       .legend = "circumscribed polygons",
       .description = "circumscribed polygon of every expanded piece (tangent graph, NF grids)",
       .style = {rgb(0x3a86ff), 0.9, {}, {}},
       .swatch = Swatch::line,
       .in_default = false,
       .draw = draw_circumscribed},
      {.name = "expanded",
       .legend = "expanded shapes",
       .description = "exact expanded shapes for --shape: offset segments and true circular "
                      "arcs, one stroke per element (collision check step 2)",
       .style = {rgb(0xe63946), 1.6, {}, {}},
       .swatch = Swatch::line,
       .in_default = true,
       .draw = draw_expanded,
       .legend_fn = expanded_legend},
      {.name = "robot",
       .legend = "robot shape",
       .description = "outline and fulcrum of the robot at every --robot-at pose, else at every "
                      "goal",
       .style = {rgb(0x7b2cbf), 1.4, rgb(0x7b2cbf, 0.16), {}},
       .swatch = Swatch::area,
       .in_default = true,
       .draw = draw_robots,
       .legend_fn = robot_legend},
      {.name = "goals",
       .legend = "goals",
       .description = "named goals: marker, heading arrow and name",
       .style = {rgb(0x1d7a6e), 1.0, rgb(0x2a9d8f), {}},
       .swatch = Swatch::dot,
       .in_default = true,
       .draw = draw_goals},
      {.name = "names",
       .legend = "obstacle names",
       .description = "obstacle names, inside the obstacle where they fit",
       .style = {rgb(0x222222), 0.0, {}, {}},
       .swatch = Swatch::text,
       .in_default = true,
       .draw = draw_names},
  };
  return table;
}

}  // namespace nav::render
