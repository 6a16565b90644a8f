#pragma once
// Debug pictures of a bundle (nav-render): SVG or PNG through Cairo, with selectable layers, a
// legend, a scale bar and table coordinates. Cairo stays in src/: this header is all a caller
// needs. Layers, colours and how to add one: docs/render.md.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nav/collision/world.hpp"
#include "nav/geometry/box.hpp"
#include "nav/geometry/vec2.hpp"
#include "nav/map/bundle.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/trajectory/log.hpp"

namespace nav::render {

enum class Format : int {
  svg = 0,  ///< vector, CSS px units at the same scale as the PNG
  png = 1,  ///< raster, opaque RGB
};
const char* to_string(Format format);
/// The format named by a path's extension (.svg or .png, any letter case); nullopt otherwise.
std::optional<Format> format_from_path(std::string_view path);

/// A `nav-run --log` trajectory (read with nav::trajectory::read_csv; docs/render.md lists the
/// columns the layer draws).
using Trajectory = trajectory::Trajectory;
using TrajectoryRow = trajectory::Row;

/// Which picture to draw.
enum class ViewKind : int {
  map = 0,        ///< the table with the selected layers
  collision = 1,  ///< the table around one arc: the three-step check of it (paper Fig. 1)
  samples = 2,    ///< the wheel-speed plane of one controller cycle (paper Figs. 2-3)
};
const char* to_string(ViewKind kind);
std::optional<ViewKind> parse_view_kind(std::string_view name);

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
  /// > 0: choose the scale so that the shown rectangle's longer side is this many px (overrides
  /// px_per_mm; the collision view's automatic zoom uses it).
  double fit_px = 0.0;
  /// Frame, coordinate ticks and labels, scale bar, title and legend; off leaves only the table
  /// background and the layers (tests count shapes that way).
  bool decorations = true;

  // ---- inputs of the planning, run and view layers (docs/render.md)
  /// `path` layer: a tangent-graph query from `from` to `to` (both needed, else nothing drawn).
  std::optional<geometry::Vec2> from, to;
  /// `path` layer: the goal's heading at `to` (rad). Given, the docking approach nav-run would
  /// take there is drawn as well (docs/docking.md): the pre-dock pose, the approach, the outline
  /// at the goal; or why there is none.
  std::optional<double> to_heading_rad;
  /// `nf` layer and the samples view: a named goal of the map.
  std::string goal;
  /// `trajectory` layer: a parsed log; robot outline every `every` rows (and at the last).
  std::optional<Trajectory> trajectory;
  int every = 20;

  ViewKind view_kind = ViewKind::map;
  /// Collision and samples views: the robot's pose and its current wheel speeds (mm/s).
  geometry::Pose probe_pose;
  double wheel_left_mm_s = 0.0, wheel_right_mm_s = 0.0;
  /// Samples view: "grid", "radial", "stochastic-grid", "stochastic-radial", or "all" (a 2 x 2
  /// panel of the four); the ranking ("dwa" or "gdwa-rhc") and the window's resolution N.
  std::string sampling = "all";
  std::string ranking = "dwa";
  int resolution = 21;
  /// Samples view: the controller checks the outline grown by this (mm), as nav-run does with
  /// its default safety margin, and steers to the path's waypoint switched as nav-run does.
  double safety_margin_mm = collision::kDefaultSafetyMargin_mm;
  double waypoint_switch_mm = planning::kDefaultWaypointSwitch_mm;
};

/// What the collision view computed (nav::collision::free_distance_along on the arc).
struct CollisionViewInfo {
  std::string status;         ///< to_string(CollisionStatus)
  std::string contact_kind;   ///< to_string(ContactKind)
  double progress = 0.0;      ///< mm, or rad turning in place
  double max_progress = 0.0;  ///< what was asked
  bool contact = false;
  geometry::Vec2 contact_point_mm;
  geometry::Pose pose_at_contact;  ///< where the robot is drawn (the end pose when free)
  int obstacle = -1, piece = -1;   ///< what it touches (Bundle::obstacles index, piece)
  int boxes_kept = 0;              ///< step 1: expanded-piece boxes the fulcrum's path enters
  int elements_crossed = 0;        ///< step 2: expanded elements the fulcrum's path crosses
};

/// One panel of the samples view.
struct SamplesPanelInfo {
  std::string sampler;
  std::string status;  ///< to_string(CycleStatus)
  int examined = 0, admissible = 0, checks = 0;
  bool has_chosen = false;
  double chosen_left_mm_s = 0.0, chosen_right_mm_s = 0.0;
  /// Wheel-speed plane to device px of the panel's zoomed plot: x = v_left, y = v_right (mm/s).
  double px_per_mm_s = 0.0;
  geometry::Vec2 origin_px;  ///< device position of (0, 0) mm/s
  geometry::Box zoom_mm_s;   ///< the plotted part of the plane (x = v_left, y = v_right)
  geometry::Vec2 to_device(double v_left, double v_right) const {
    return {origin_px.x + v_left * px_per_mm_s, origin_px.y - v_right * px_per_mm_s};
  }
};

/// What a render drew and computed, for callers that check pictures against the computations.
struct RenderInfo {
  struct LayerCount {
    std::string layer;
    int count = 0;
  };
  std::vector<LayerCount> layers;  ///< items per layer drawn, bottom to top
  std::optional<CollisionViewInfo> collision;
  std::vector<SamplesPanelInfo> panels;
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
/// `info`, when given, receives what was drawn and computed.
std::string render_to_bytes(const map::Bundle& bundle, const RenderOptions& options, Format format,
                            RenderInfo* info = nullptr);

/// Renders to `path` (format from the extension) atomically: a temporary file in the same
/// directory, renamed over `path` only when complete. Throws nav::Error on bad options or I/O.
void render_to_file(const map::Bundle& bundle, const RenderOptions& options,
                    const std::string& path, RenderInfo* info = nullptr);

}  // namespace nav::render
