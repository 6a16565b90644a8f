#pragma once
// Debug pictures of a bundle (nav-render): SVG or PNG through Cairo, with selectable layers, a
// legend, a scale bar and table coordinates. Cairo stays in src/: this header is all a caller
// needs. Layers, colours and how to add one: docs/render.md.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nav/geometry/box.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/bundle.hpp"

namespace nav::render {

enum class Format : int {
  svg = 0,  ///< vector, CSS px units at the same scale as the PNG
  png = 1,  ///< raster, opaque RGB
};
const char* to_string(Format format);
/// The format named by a path's extension (.svg or .png, any letter case); nullopt otherwise.
std::optional<Format> format_from_path(std::string_view path);

/// A robot shape drawn at a pose by the `robot` layer.
struct RobotAt {
  geometry::Pose pose;
  std::string shape;  ///< empty: RenderOptions::shape
};

struct RenderOptions {
  /// Layer names to draw (see available_layers()); they are always drawn in the registry's
  /// bottom-to-top order, whatever the order here. Empty: default_layers().
  std::vector<std::string> layers;
  /// Robot shape whose expanded obstacles (expanded, circumscribed, boxes) and outline are drawn.
  std::string shape = "default";
  /// Poses for the `robot` layer; empty: the robot at every goal.
  std::vector<RobotAt> robots;
  /// The world rectangle to show, in mm; nullopt: the whole table.
  std::optional<geometry::Box> view_mm;
  /// Device units per world mm: PNG pixels, or SVG CSS px (the SVG has the PNG's layout).
  double px_per_mm = 0.3;
  /// Frame, coordinate ticks and labels, scale bar, title and legend; off leaves only the table
  /// background and the layers (tests count shapes that way).
  bool decorations = true;
};

/// What one layer draws, for `--layers` and the legend.
struct LayerInfo {
  std::string name;
  std::string description;
  bool in_default = false;
};
/// Every layer, bottom to top.
std::vector<LayerInfo> available_layers();
std::vector<std::string> default_layers();

/// Largest picture side the renderer accepts, in device units (px).
inline constexpr int max_picture_side_px = 16384;

/// Where the picture puts the world: its size and the world mm -> device px map (y flipped).
struct PictureGeometry {
  int width_px = 0;
  int height_px = 0;
  double px_per_mm = 0.0;
  geometry::Vec2 world_origin_px;  ///< device position of the world origin (a table corner)
  geometry::Vec2 to_device(geometry::Vec2 world_mm) const {
    return {world_origin_px.x + world_mm.x * px_per_mm, world_origin_px.y - world_mm.y * px_per_mm};
  }
};
/// The geometry render_to_bytes() will use for this bundle and these options.
PictureGeometry picture_geometry(const map::Bundle& bundle, const RenderOptions& options);

/// Checks what can be checked without a bundle: layer names and the scale. Throws nav::Error.
void validate_options(const RenderOptions& options);

/// Renders the picture into memory. Throws nav::Error for an unknown layer or shape, a scale
/// outside (0, 20] px/mm or a picture larger than max_picture_side_px. Same inputs, same bytes.
std::string render_to_bytes(const map::Bundle& bundle, const RenderOptions& options, Format format);

/// Renders to `path` (format from the extension) atomically: a temporary file in the same
/// directory, renamed over `path` only when complete. Throws nav::Error on bad options or I/O.
void render_to_file(const map::Bundle& bundle, const RenderOptions& options,
                    const std::string& path);

}  // namespace nav::render
