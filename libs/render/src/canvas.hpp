#pragma once
// The drawing core over Cairo: world millimetres (y up) to device units (y down), paths built in
// world coordinates and stroked with widths and dashes in device px, so a layer never thinks
// about the transform. Internal to nav::render (includes cairo.h).

#include <cairo.h>

#include <span>
#include <string>
#include <vector>

#include "nav/geometry/box.hpp"
#include "nav/geometry/expansion.hpp"
#include "nav/geometry/vec2.hpp"

namespace nav::render {

/// Straight (not premultiplied) colour; the default, alpha 0, means "none".
struct Rgba {
  double r = 0.0, g = 0.0, b = 0.0, a = 0.0;
};
/// 0xRRGGBB with an alpha in [0, 1].
constexpr Rgba rgb(unsigned hex, double alpha = 1.0) {
  return {static_cast<double>((hex >> 16) & 0xffu) / 255.0,
          static_cast<double>((hex >> 8) & 0xffu) / 255.0, static_cast<double>(hex & 0xffu) / 255.0,
          alpha};
}

/// How a layer paints: line widths and dash lengths in device px at scale 1 (Canvas::ui scales
/// them with the picture), a fill when fill.a > 0, a stroke when line_width_px > 0.
struct Style {
  Rgba stroke;
  double line_width_px = 1.0;
  Rgba fill;
  std::vector<double> dash_px;  ///< on, off, ...; empty: solid
};

enum class Anchor : int { left = 0, center = 1, right = 2 };

class Canvas {
 public:
  /// world_view: the table area plus margin to map onto the device rectangle whose top-left
  /// corner is origin_px; scale_px_per_mm device units per mm; ui_scale multiplies every px size
  /// (line widths, fonts, markers) so pictures at different resolutions look alike.
  Canvas(cairo_t* cr, const geometry::Box& world_view, geometry::Vec2 origin_px,
         double scale_px_per_mm, double ui_scale);

  cairo_t* cairo() const { return cr_; }
  double scale_px_per_mm() const { return scale_; }
  double ui() const { return ui_; }
  geometry::Vec2 to_device(geometry::Vec2 world_mm) const;

  // Path building in world mm. arc_ccw follows the world's counter-clockwise sense.
  void begin_path();
  void move_to(geometry::Vec2 p);
  void line_to(geometry::Vec2 p);
  void arc_ccw(geometry::Vec2 center, double radius_mm, double start_rad, double end_rad);
  void close_path();
  void add_polygon(std::span<const geometry::Vec2> polygon);
  /// One element of an expanded piece: its segment, or its true circular arc.
  void add_element(const geometry::ExpandedElement& element);
  /// Fills and/or strokes the current path as the style says, then clears it.
  void paint_path(const Style& style);

  // Helpers that build and paint one path each (one SVG <path> each).
  void polygon(std::span<const geometry::Vec2> polygon, const Style& style);
  void segment(geometry::Vec2 a, geometry::Vec2 b, const Style& style);
  void box(const geometry::Box& box, const Style& style);
  /// A disc of a fixed device size (markers).
  void dot(geometry::Vec2 center, double radius_px, const Style& style);
  /// A filled arrow from `from` pointing along heading_rad, of a fixed device length.
  void arrow(geometry::Vec2 from, double heading_rad, double length_px, const Style& style);

  /// Text at a world point, offset in device px (x right, y down), size in px at ui scale 1.
  void text(geometry::Vec2 world_mm, geometry::Vec2 offset_px, const std::string& text,
            double size_px, Rgba colour, Anchor anchor = Anchor::left, bool bold = false);
  /// Text at a device point (decorations); baseline at y.
  void device_text(geometry::Vec2 device_px, const std::string& text, double size_px, Rgba colour,
                   Anchor anchor = Anchor::left, bool bold = false);
  double text_width_px(const std::string& text, double size_px, bool bold = false);

  /// Restricts drawing to the world view rectangle until reset_clip().
  void clip_to_view();
  void reset_clip();

 private:
  void set_world_matrix();
  void set_font(double size_px, bool bold);

  cairo_t* cr_;
  geometry::Box view_;
  geometry::Vec2 origin_px_;
  double scale_;
  double ui_;
  cairo_matrix_t world_;
};

void set_source(cairo_t* cr, Rgba c);

}  // namespace nav::render
