#pragma once
// The layer registry: one row per layer (name, legend text, style, draw function), drawn bottom
// to top in registry order. Adding a layer is one draw function plus one row in registry.cpp
// (docs/render.md).

#include <cstdio>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "nav/map/bundle.hpp"
#include "nav/render/render.hpp"

namespace nav::render {

/// v with `decimals` digits after the point, for labels ("%.1f").
inline std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

enum class Swatch : int {
  line = 0,  ///< a stroke sample
  area = 1,  ///< a filled square with its outline
  dot = 2,   ///< a marker
  text = 3,  ///< a text sample
  ramp = 4,  ///< a colour ramp (Layer::ramp)
};

/// What a draw function reports besides its count.
struct SceneOut {
  struct Row {
    std::string label;
    Style style;
    Swatch swatch;
  };
  std::vector<Row> rows;       ///< extra legend rows under this layer's (what its parts mean)
  std::string label;           ///< legend text for this layer; empty: the registry's
  RenderInfo* info = nullptr;  ///< the caller's, or nullptr
};

/// What a layer may draw from: the bundle, the options, and the selected robot shape's data.
struct Scene {
  const map::Bundle& bundle;
  const RenderOptions& options;
  const map::RobotShape& robot_shape;  ///< the map's polygon of options.shape
  const map::ShapeGeometry& expanded;  ///< the bundle's expanded pieces for options.shape
  geometry::Box view;                  ///< world rectangle on the picture (items outside it are
                                       ///< left out, and not counted)
  SceneOut* out = nullptr;
};

/// Colour ramps (t in [0, 1]) of the colour-mapped layers, shared with the legend.
Rgba nf_colour(double t);
Rgba speed_colour(double t);
using RampFn = Rgba (*)(double t);

/// Draws the layer and returns how many items it drew (shown in the legend).
using DrawFn = int (*)(Canvas& canvas, const Scene& scene, const Style& style);
/// Legend text that depends on the scene (e.g. the expansion radius); nullptr: Layer::legend.
using LegendFn = std::string (*)(const Scene& scene);

struct Layer {
  const char* name;
  const char* legend;       ///< short legend label
  const char* description;  ///< for --help and docs/render.md
  Style style;
  Swatch swatch;
  bool in_default;
  DrawFn draw;
  LegendFn legend_fn = nullptr;
  RampFn ramp = nullptr;
};

/// Every layer, bottom to top.
const std::vector<Layer>& layer_registry();

// Map layers (layers_map.cpp).
int draw_obstacles(Canvas& canvas, const Scene& scene, const Style& style);
int draw_pieces(Canvas& canvas, const Scene& scene, const Style& style);
int draw_boxes(Canvas& canvas, const Scene& scene, const Style& style);
int draw_circumscribed(Canvas& canvas, const Scene& scene, const Style& style);
int draw_expanded(Canvas& canvas, const Scene& scene, const Style& style);
int draw_robots(Canvas& canvas, const Scene& scene, const Style& style);
int draw_goals(Canvas& canvas, const Scene& scene, const Style& style);
int draw_names(Canvas& canvas, const Scene& scene, const Style& style);
std::string expanded_legend(const Scene& scene);
std::string robot_legend(const Scene& scene);

// Planning layers (layers_planning.cpp).
int draw_nf(Canvas& canvas, const Scene& scene, const Style& style);
int draw_graph(Canvas& canvas, const Scene& scene, const Style& style);
int draw_path(Canvas& canvas, const Scene& scene, const Style& style);
/// The contour step of an NF grid (mm): a nice number giving about 12 levels up to its largest
/// finite value; 0 when it has none.
double nf_contour_step(const map::NavGrid& grid);

// Run layers (layers_run.cpp).
int draw_trajectory(Canvas& canvas, const Scene& scene, const Style& style);
/// Speed bin (0 ... kSpeedBins - 1) of a fulcrum speed for the trajectory's colours.
inline constexpr int kSpeedBins = 16;
int speed_bin(double speed_mm_s, double max_speed_mm_s);

// The collision view's overlay (view_collision.cpp).
int draw_arc_check(Canvas& canvas, const Scene& scene, const Style& style);

/// True when the segment ab meets the box (closed).
bool segment_meets_box(geometry::Vec2 a, geometry::Vec2 b, const geometry::Box& box);

}  // namespace nav::render
