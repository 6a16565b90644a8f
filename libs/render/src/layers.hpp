#pragma once
// The layer registry: one row per layer (name, legend text, style, draw function), drawn bottom
// to top in registry order. Adding a layer is one draw function plus one row in registry.cpp
// (docs/render.md).

#include <string>
#include <vector>

#include "canvas.hpp"
#include "nav/map/bundle.hpp"
#include "nav/render/render.hpp"

namespace nav::render {

/// What a layer may draw from: the bundle, the options, and the selected robot shape's data.
struct Scene {
  const map::Bundle& bundle;
  const RenderOptions& options;
  const map::RobotShape& robot_shape;  ///< the map's polygon of options.shape
  const map::ShapeGeometry& expanded;  ///< the bundle's expanded pieces for options.shape
};

/// Draws the layer and returns how many items it drew (shown in the legend).
using DrawFn = int (*)(Canvas& canvas, const Scene& scene, const Style& style);
/// Legend text that depends on the scene (e.g. the expansion radius); nullptr: Layer::legend.
using LegendFn = std::string (*)(const Scene& scene);

enum class Swatch : int {
  line = 0,  ///< a stroke sample
  area = 1,  ///< a filled square with its outline
  dot = 2,   ///< a marker
  text = 3,  ///< a text sample
};

struct Layer {
  const char* name;
  const char* legend;       ///< short legend label
  const char* description;  ///< for --help and docs/render.md
  Style style;
  Swatch swatch;
  bool in_default;
  DrawFn draw;
  LegendFn legend_fn = nullptr;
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

}  // namespace nav::render
