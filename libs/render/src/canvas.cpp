#include "canvas.hpp"

#include <cmath>
#include <numbers>

namespace nav::render {

using geometry::Vec2;

void set_source(cairo_t* cr, Rgba c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

Canvas::Canvas(cairo_t* cr, const geometry::Box& world_view, Vec2 origin_px, double scale_px_per_mm,
               double ui_scale)
    : cr_(cr), view_(world_view), origin_px_(origin_px), scale_(scale_px_per_mm), ui_(ui_scale) {
  // y up: device y grows downwards from the view's top edge.
  cairo_matrix_init(&world_, scale_, 0.0, 0.0, -scale_, origin_px_.x - view_.min.x * scale_,
                    origin_px_.y + view_.max.y * scale_);
  // Fixed font rendering, so the output does not depend on the user's fontconfig settings.
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr_, fo);
  cairo_font_options_destroy(fo);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Vec2 Canvas::to_device(Vec2 p) const {
  double x = p.x, y = p.y;
  cairo_matrix_transform_point(&world_, &x, &y);
  return {x, y};
}

void Canvas::set_world_matrix() { cairo_set_matrix(cr_, &world_); }

void Canvas::begin_path() {
  cairo_new_path(cr_);
  set_world_matrix();
}
void Canvas::move_to(Vec2 p) { cairo_move_to(cr_, p.x, p.y); }
void Canvas::line_to(Vec2 p) { cairo_line_to(cr_, p.x, p.y); }
void Canvas::arc_ccw(Vec2 c, double radius_mm, double start_rad, double end_rad) {
  cairo_arc(cr_, c.x, c.y, radius_mm, start_rad, end_rad);
}
void Canvas::close_path() { cairo_close_path(cr_); }
void Canvas::add_element(const geometry::ExpandedElement& e) {
  if (e.kind == geometry::ExpandedElement::Kind::arc) {
    arc_ccw(e.center, e.radius_mm, e.start_angle_rad, e.start_angle_rad + e.sweep_rad);
  } else {
    move_to(e.a);
    line_to(e.b);
  }
}
void Canvas::add_polygon(std::span<const Vec2> polygon) {
  if (polygon.empty()) return;
  move_to(polygon[0]);
  for (std::size_t i = 1; i < polygon.size(); ++i) line_to(polygon[i]);
  close_path();
}

void Canvas::paint_path(const Style& style) {
  // The path is already in device coordinates; widths and dashes are device px.
  cairo_identity_matrix(cr_);
  const bool stroke = style.line_width_px > 0.0 && style.stroke.a > 0.0;
  if (style.fill.a > 0.0) {
    set_source(cr_, style.fill);
    if (stroke) {
      cairo_fill_preserve(cr_);
    } else {
      cairo_fill(cr_);
    }
  }
  if (stroke) {
    set_source(cr_, style.stroke);
    cairo_set_line_width(cr_, style.line_width_px * ui_);
    std::vector<double> dash = style.dash_px;
    for (double& d : dash) d *= ui_;
    cairo_set_dash(cr_, dash.data(), static_cast<int>(dash.size()), 0.0);
    cairo_stroke(cr_);
  }
  cairo_new_path(cr_);
}

void Canvas::polygon(std::span<const Vec2> poly, const Style& style) {
  begin_path();
  add_polygon(poly);
  paint_path(style);
}

void Canvas::segment(Vec2 a, Vec2 b, const Style& style) {
  begin_path();
  move_to(a);
  line_to(b);
  paint_path(style);
}

void Canvas::box(const geometry::Box& b, const Style& style) {
  begin_path();
  cairo_rectangle(cr_, b.min.x, b.min.y, b.width(), b.height());
  paint_path(style);
}

void Canvas::dot(Vec2 center, double radius_px, const Style& style) {
  const Vec2 d = to_device(center);
  cairo_new_path(cr_);
  cairo_identity_matrix(cr_);
  cairo_arc(cr_, d.x, d.y, radius_px * ui_, 0.0, 2.0 * std::numbers::pi);
  cairo_close_path(cr_);
  paint_path(style);
}

void Canvas::arrow(Vec2 from, double heading_rad, double length_px, const Style& style) {
  // Built in device px (y down, so the heading's sine flips), as one filled outline.
  const Vec2 o = to_device(from);
  const Vec2 u{std::cos(heading_rad), -std::sin(heading_rad)};
  const Vec2 n{-u.y, u.x};
  const double len = length_px * ui_, head = 0.38 * len, half_head = 0.2 * len,
               half_shaft = 0.05 * len;
  const Vec2 base = o + u * (len - head), tip = o + u * len;
  const Vec2 pts[] = {o + n * half_shaft,   base + n * half_shaft, base + n * half_head, tip,
                      base - n * half_head, base - n * half_shaft, o - n * half_shaft};
  cairo_new_path(cr_);
  cairo_identity_matrix(cr_);
  cairo_move_to(cr_, pts[0].x, pts[0].y);
  for (const Vec2& p : pts) cairo_line_to(cr_, p.x, p.y);
  cairo_close_path(cr_);
  paint_path(style);
}

void Canvas::set_font(double size_px, bool bold) {
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size_px * ui_);
}

double Canvas::text_width_px(const std::string& text, double size_px, bool bold) {
  cairo_identity_matrix(cr_);
  set_font(size_px, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, text.c_str(), &e);
  return e.x_advance;
}

void Canvas::device_text(Vec2 p, const std::string& text, double size_px, Rgba colour,
                         Anchor anchor, bool bold) {
  if (text.empty()) return;
  const double w = text_width_px(text, size_px, bold);
  const double x = anchor == Anchor::left ? p.x : anchor == Anchor::center ? p.x - w / 2 : p.x - w;
  cairo_new_path(cr_);
  set_source(cr_, colour);
  cairo_move_to(cr_, x, p.y);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
}

void Canvas::text(Vec2 world_mm, Vec2 offset_px, const std::string& text, double size_px,
                  Rgba colour, Anchor anchor, bool bold) {
  device_text(to_device(world_mm) + offset_px * ui_, text, size_px, colour, anchor, bold);
}

void Canvas::clip_to_view() {
  begin_path();
  cairo_rectangle(cr_, view_.min.x, view_.min.y, view_.width(), view_.height());
  cairo_identity_matrix(cr_);
  cairo_clip(cr_);
}

void Canvas::reset_clip() { cairo_reset_clip(cr_); }

}  // namespace nav::render
