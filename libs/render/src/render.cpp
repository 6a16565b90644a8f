// Picture layout, decorations (frame, ticks, scale bar, title, legend), Cairo surfaces and the
// atomic file write.

#include "nav/render/render.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>

#include "canvas.hpp"
#include "layers.hpp"
#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "nav/dwa/controller.hpp"
#include "png_writer.hpp"
#include "views.hpp"

#if defined(NAV_SANITIZED)
// Fontconfig (through Cairo's text) keeps its caches until the process ends, by design;
// LeakSanitizer would report them in every program of the sanitizer build that draws text.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif

namespace nav::render {

using geometry::Box;
using geometry::Vec2;

const char* to_string(Format format) {
  switch (format) {
    case Format::svg:
      return "svg";
    case Format::png:
      return "png";
  }
  return "?";
}

std::optional<Format> format_from_path(std::string_view path) {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos || path.find('/', dot) != std::string_view::npos) {
    return std::nullopt;
  }
  std::string ext(path.substr(dot + 1));
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "svg") return Format::svg;
  if (ext == "png") return Format::png;
  return std::nullopt;
}

const char* to_string(ViewKind kind) {
  switch (kind) {
    case ViewKind::map:
      return "map";
    case ViewKind::collision:
      return "collision";
    case ViewKind::samples:
      return "samples";
  }
  return "?";
}

std::optional<ViewKind> parse_view_kind(std::string_view name) {
  if (name == "map") return ViewKind::map;
  if (name == "collision") return ViewKind::collision;
  if (name == "samples") return ViewKind::samples;
  return std::nullopt;
}

std::vector<LayerInfo> available_layers() {
  std::vector<LayerInfo> out;
  for (const Layer& l : layer_registry()) out.push_back({l.name, l.description, l.in_default});
  return out;
}

std::vector<std::string> default_layers() {
  std::vector<std::string> out;
  for (const Layer& l : layer_registry()) {
    if (l.in_default) out.emplace_back(l.name);
  }
  return out;
}

namespace {

// Colours of the picture itself (layers carry their own in the registry).
constexpr Rgba kPaper = rgb(0xffffff);
constexpr Rgba kTable = rgb(0xf7f5ef);
constexpr Rgba kInk = rgb(0x333333);
constexpr Rgba kFaint = rgb(0x777777);

// Device sizes at ui scale 1, for a table about 900 px wide.
constexpr double kReferenceWidthPx = 900.0;
constexpr double kViewPadPx = 8.0;
constexpr double kLeftPx = 46.0, kBottomPx = 52.0, kTopPx = 30.0, kLegendPx = 260.0;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The smallest "nice" step (1, 2, 2.5, 5 x 10^k mm) that is at least min_mm.
double nice_step(double min_mm) {
  double decade = std::pow(10.0, std::floor(std::log10(min_mm)));
  for (;;) {
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      if (m * decade >= min_mm * (1 - 1e-12)) return m * decade;
    }
    decade *= 10.0;
  }
}

struct Layout {
  double scale = 0.0;  // px per mm
  double ui = 1.0;
  Box table;            // world mm
  Box shown;            // world mm: the table, or RenderOptions::view_mm
  Box view;             // world mm: shown plus padding
  Vec2 view_origin_px;  // top-left corner of the view on the device
  int width_px = 0, height_px = 0;
};

// The collision view without --view: the robot's sweep up to the contact, with room around it.
Box collision_view(const map::Bundle& bundle, const RenderOptions& o) {
  const CollisionProbe p = probe_collision(bundle, o);
  Box b = p.swept;
  b.add(p.result.contact.point_mm);
  b = b.inflated(250.0);
  const double w = std::max(b.width(), 900.0), h = std::max(b.height(), 600.0);
  const Vec2 c = (b.min + b.max) / 2;
  return {{c.x - w / 2, c.y - h / 2}, {c.x + w / 2, c.y + h / 2}};
}

Layout make_layout(const map::Bundle& bundle, const RenderOptions& o) {
  Layout l;
  l.scale = o.px_per_mm;
  const map::Table& t = bundle.map.table;
  l.table = {{0.0, 0.0}, {t.width_mm, t.height_mm}};
  l.shown = o.view_mm                            ? *o.view_mm
            : o.view_kind == ViewKind::collision ? collision_view(bundle, o)
                                                 : l.table;
  if (o.fit_px > 0.0) l.scale = o.fit_px / std::max(l.shown.width(), l.shown.height());
  l.ui = std::clamp(std::max(l.shown.width(), l.shown.height()) * l.scale / kReferenceWidthPx, 0.5,
                    6.0);
  const double pad_mm = kViewPadPx * l.ui / l.scale;
  l.view = l.shown.inflated(pad_mm);
  const double left = o.decorations ? kLeftPx * l.ui : 0.0;
  const double top = o.decorations ? kTopPx * l.ui : 0.0;
  const double right = o.decorations ? kLegendPx * l.ui : 0.0;
  const double bottom = o.decorations ? kBottomPx * l.ui : 0.0;
  l.view_origin_px = {std::round(left), std::round(top)};
  const double w = left + l.view.width() * l.scale + right;
  // Tall enough for a legend of every layer, however flat the view.
  const double legend_px =
      o.decorations ? (34.0 + 17.0 * static_cast<double>(layer_registry().size() + 6)) * l.ui : 0.0;
  const double h = std::max(top + l.view.height() * l.scale + bottom, top + legend_px + 8.0 * l.ui);
  if (!(w <= max_picture_side_px && h <= max_picture_side_px)) {
    throw Error("the picture would be " + number(std::ceil(w)) + " x " + number(std::ceil(h)) +
                " px, more than " + std::to_string(max_picture_side_px) +
                " px on a side: lower --px-per-mm");
  }
  l.width_px = std::max(1, static_cast<int>(std::ceil(w)));
  l.height_px = std::max(1, static_cast<int>(std::ceil(h)));
  return l;
}

void draw_ticks(Canvas& c, const Layout& l) {
  cairo_t* cr = c.cairo();
  const double u = l.ui;
  const double label_mm = nice_step(60.0 * u / l.scale);
  const double mantissa = label_mm / std::pow(10.0, std::floor(std::log10(label_mm)));
  const double minor_mm = label_mm / (std::abs(mantissa - 2.0) < 1e-9 ? 4.0 : 5.0);
  const Vec2 bl = c.to_device(l.shown.min), tr = c.to_device(l.shown.max);
  const double gap = kViewPadPx * u;  // ticks start at the view's edge, outside the table
  auto tick = [&](Vec2 a, Vec2 b) {
    cairo_move_to(cr, a.x, a.y);
    cairo_line_to(cr, b.x, b.y);
  };
  const int per_label = static_cast<int>(std::lround(label_mm / minor_mm));
  auto labelled = [&](int i) { return ((i % per_label) + per_label) % per_label == 0; };
  const int x0 = static_cast<int>(std::ceil(l.shown.min.x / minor_mm - 1e-9));
  const int x1 = static_cast<int>(std::floor(l.shown.max.x / minor_mm + 1e-9));
  const int y0 = static_cast<int>(std::ceil(l.shown.min.y / minor_mm - 1e-9));
  const int y1 = static_cast<int>(std::floor(l.shown.max.y / minor_mm + 1e-9));
  cairo_identity_matrix(cr);
  cairo_new_path(cr);
  set_source(cr, kInk);
  cairo_set_line_width(cr, 0.8 * u);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  for (int i = x0; i <= x1; ++i) {
    const double x = c.to_device({i * minor_mm, 0.0}).x;
    const double len = (labelled(i) ? 6.0 : 3.0) * u;
    tick({x, bl.y + gap}, {x, bl.y + gap + len});
  }
  for (int i = y0; i <= y1; ++i) {
    const double y = c.to_device({0.0, i * minor_mm}).y;
    const double len = (labelled(i) ? 6.0 : 3.0) * u;
    tick({bl.x - gap, y}, {bl.x - gap - len, y});
  }
  cairo_stroke(cr);
  for (int i = x0; i <= x1; ++i) {
    if (!labelled(i)) continue;
    const double x = c.to_device({i * minor_mm, 0.0}).x;
    c.device_text({x, bl.y + gap + 17.0 * u}, number(i * minor_mm), 9.0, kInk, Anchor::center);
  }
  for (int i = y0; i <= y1; ++i) {
    if (!labelled(i)) continue;
    const double y = c.to_device({0.0, i * minor_mm}).y;
    c.device_text({bl.x - gap - 8.0 * u, y + 3.2 * u}, number(i * minor_mm), 9.0, kInk,
                  Anchor::right);
  }
  c.device_text({tr.x + gap + 14.0 * u, bl.y + gap + 17.0 * u}, "x mm", 9.0, kFaint);
  c.device_text({bl.x - gap - 8.0 * u, tr.y - gap - 4.0 * u}, "y mm", 9.0, kFaint, Anchor::right);
}

void draw_scale_bar(Canvas& c, const Layout& l) {
  cairo_t* cr = c.cairo();
  const double u = l.ui;
  const double len_mm = nice_step(120.0 * u / l.scale);
  const double len_px = len_mm * l.scale;
  const Vec2 bl = c.to_device(l.shown.min);
  const double x0 = bl.x, y0 = bl.y + kViewPadPx * u + 30.0 * u, h = 5.0 * u;
  cairo_identity_matrix(cr);
  for (int i = 0; i < 4; ++i) {
    cairo_rectangle(cr, x0 + i * len_px / 4, y0, len_px / 4, h);
    set_source(cr, i % 2 == 0 ? kInk : kPaper);
    cairo_fill_preserve(cr);
    set_source(cr, kInk);
    cairo_set_line_width(cr, 0.8 * u);
    cairo_stroke(cr);
  }
  c.device_text({x0 + len_px + 6.0 * u, y0 + h}, number(len_mm) + " mm", 9.0, kInk);
}

struct Drawn {
  const Layer* layer;
  int count;
  std::string label;
  std::vector<SceneOut::Row> rows;
};

void draw_swatch(Canvas& c, const Layer& layer, Vec2 at, double u,
                 const SceneOut::Row* row = nullptr) {
  cairo_t* cr = c.cairo();
  const Style& s = row != nullptr ? row->style : layer.style;
  const Swatch swatch = row != nullptr ? row->swatch : layer.swatch;
  cairo_identity_matrix(cr);
  cairo_new_path(cr);
  const double w = 22.0 * u, h = 10.0 * u;
  switch (swatch) {
    case Swatch::area:
      cairo_rectangle(cr, at.x, at.y, w, h);
      break;
    case Swatch::line:
      cairo_move_to(cr, at.x, at.y + h / 2);
      cairo_line_to(cr, at.x + w, at.y + h / 2);
      break;
    case Swatch::dot:
      cairo_arc(cr, at.x + w / 2, at.y + h / 2, h / 2, 0.0, 2.0 * std::numbers::pi);
      break;
    case Swatch::text:
      c.device_text({at.x + 2.0 * u, at.y + h}, "Ab", 10.0, s.stroke);
      return;
    case Swatch::ramp:
      for (int i = 0; i < 8; ++i) {
        cairo_rectangle(cr, at.x + w * i / 8.0, at.y, w / 8.0 + 0.05 * u, h);
        set_source(cr, layer.ramp((i + 0.5) / 8.0));
        cairo_fill(cr);
      }
      return;
  }
  Style scaled = s;
  // Thin layers get a thicker sample so their colour is readable in the legend.
  if (swatch == Swatch::line) scaled.line_width_px = std::max(s.line_width_px, 1.6);
  if (swatch == Swatch::area && scaled.fill.a < 0.5) scaled.fill.a = 0.35;
  if (swatch == Swatch::dot) scaled.line_width_px = std::min(s.line_width_px, 1.2);
  c.paint_path(scaled);
}

void draw_legend(Canvas& c, const Layout& l, const std::vector<Drawn>& drawn) {
  cairo_t* cr = c.cairo();
  const double u = l.ui;
  const Vec2 tr = c.to_device(l.view.max);
  const double x = tr.x + 14.0 * u, w = kLegendPx * u - 24.0 * u;
  const double row = 17.0 * u;
  std::size_t rows = drawn.size();
  for (const Drawn& d : drawn) rows += d.rows.size();
  const double h = 28.0 * u + row * static_cast<double>(rows) + 6.0 * u;
  const double y = tr.y;
  cairo_identity_matrix(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, w, h);
  set_source(cr, kPaper);
  cairo_fill_preserve(cr);
  set_source(cr, rgb(0xbbbbbb));
  cairo_set_line_width(cr, 1.0 * u);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_stroke(cr);
  c.device_text({x + 10.0 * u, y + 18.0 * u}, "Layers", 10.5, kInk, Anchor::left, true);
  double ry = y + 28.0 * u;
  for (const Drawn& d : drawn) {
    draw_swatch(c, *d.layer, {x + 10.0 * u, ry}, u);
    c.device_text({x + 40.0 * u, ry + 9.0 * u}, d.label + " (" + std::to_string(d.count) + ")", 9.0,
                  kInk);
    ry += row;
    for (const SceneOut::Row& r : d.rows) {
      draw_swatch(c, *d.layer, {x + 18.0 * u, ry}, u, &r);
      c.device_text({x + 48.0 * u, ry + 9.0 * u}, r.label, 8.5, kInk);
      ry += row;
    }
  }
}

void draw_title(Canvas& c, const Layout& l, const Scene& scene) {
  const double u = l.ui;
  const Vec2 tl = c.to_device({l.view.min.x, l.view.max.y});
  const Vec2 tr = c.to_device(l.view.max);
  const map::Bundle& b = scene.bundle;
  c.device_text({tl.x, tl.y - 10.0 * u}, b.map.name, 12.0, kInk, Anchor::left, true);
  const double name_w = c.text_width_px(b.map.name, 12.0, true);
  c.device_text({tl.x + name_w + 10.0 * u, tl.y - 10.0 * u},
                number(b.map.table.width_mm) + " x " + number(b.map.table.height_mm) +
                    " mm, shape '" + scene.options.shape + "'",
                9.5, kFaint);
  c.device_text({tr.x, tl.y - 10.0 * u}, number(l.scale) + " px/mm", 9.0, kFaint, Anchor::right);
}

// Everything a render needs resolved up front, so drawing itself cannot fail half way.
struct Resolved {
  std::vector<const Layer*> layers;
  const map::RobotShape* shape = nullptr;
  const map::ShapeGeometry* expanded = nullptr;
};

Resolved resolve(const map::Bundle& bundle, const RenderOptions& o) {
  validate_options(o);
  Resolved r;
  std::vector<std::string> wanted = o.layers;
  if (wanted.empty()) {
    wanted = o.view_kind == ViewKind::collision
                 ? std::vector<std::string>{"obstacles", "pieces", "expanded", "goals", "names"}
                 : default_layers();
  }
  if (o.view_kind == ViewKind::collision) wanted.emplace_back("arc");
  for (const Layer& l : layer_registry()) {
    if (std::find(wanted.begin(), wanted.end(), l.name) != wanted.end()) r.layers.push_back(&l);
  }
  auto shape_names = [&] {
    std::string s;
    for (const map::RobotShape& rs : bundle.map.robot.shapes) {
      s += std::string(s.empty() ? "" : ", ") + rs.name;
    }
    return s;
  };
  r.shape = bundle.map.robot.find_shape(o.shape);
  r.expanded = bundle.find_shape(o.shape);
  if (r.shape == nullptr || r.expanded == nullptr) {
    throw Error("unknown robot shape '" + o.shape + "': the bundle has " + shape_names());
  }
  for (const RobotAt& at : o.robots) {
    if (!at.shape.empty() && bundle.map.robot.find_shape(at.shape) == nullptr) {
      throw Error("unknown robot shape '" + at.shape + "': the bundle has " + shape_names());
    }
  }
  auto has = [&](const char* name) {
    return std::any_of(r.layers.begin(), r.layers.end(),
                       [&](const Layer* l) { return std::strcmp(l->name, name) == 0; });
  };
  auto goal_names = [&] {
    std::string s;
    for (const map::Goal& g : bundle.map.goals) s += std::string(s.empty() ? "" : ", ") + g.name;
    return s;
  };
  const bool wants_goal = o.view_kind == ViewKind::samples || (has("nf") && !o.goal.empty());
  if (wants_goal) {
    if (o.goal.empty())
      throw Error("the samples view needs --goal NAME (one of " + goal_names() + ")");
    if (std::none_of(bundle.map.goals.begin(), bundle.map.goals.end(),
                     [&](const map::Goal& g) { return g.name == o.goal; })) {
      throw Error("unknown goal '" + o.goal + "': the map has " + goal_names());
    }
  }
  const bool wants_nf = (has("nf") && !o.goal.empty()) ||
                        (o.view_kind == ViewKind::samples && o.ranking == "gdwa-rhc");
  if (wants_nf && bundle.find_nav_grid(o.goal, o.shape) == nullptr) {
    throw Error("the bundle has no NF grid for goal '" + o.goal + "' and shape '" + o.shape +
                "' (nav-map build computes one per named goal and shape)");
  }
  if (o.trajectory && has("trajectory")) {
    for (std::size_t i = 0; i < o.trajectory->rows.size(); ++i) {
      const std::string& s = o.trajectory->rows[i].shape;
      if (!s.empty() && bundle.map.robot.find_shape(s) == nullptr) {
        throw Error(SourceLocation{o.trajectory->source, 0, 0},
                    "row " + std::to_string(i + 1) + ": unknown robot shape '" + s +
                        "': the bundle has " + shape_names());
      }
    }
  }
  if (o.view_kind != ViewKind::map) {
    const geometry::Pose& p = o.probe_pose;
    if (!(std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.theta_rad) &&
          std::isfinite(o.wheel_left_mm_s) && std::isfinite(o.wheel_right_mm_s))) {
      throw Error("the pose and the wheel speeds must be finite numbers");
    }
  }
  if (o.view_kind == ViewKind::samples) {
    samplers_of(o);
    if (!dwa::parse_ranking(o.ranking)) {
      throw Error("--ranking '" + o.ranking + "': expected dwa or gdwa-rhc");
    }
    if (o.resolution < 2 || o.resolution > 200) {
      throw Error("--resolution " + std::to_string(o.resolution) + ": expected 2 ... 200");
    }
  }
  return r;
}

void draw_picture(cairo_t* cr, const map::Bundle& bundle, const RenderOptions& o, const Layout& l,
                  const Resolved& r, RenderInfo* info) {
  Canvas c(cr, l.view, l.view_origin_px, l.scale, l.ui);
  SceneOut out;
  out.info = info;
  const Scene scene{bundle, o, *r.shape, *r.expanded, l.view, &out};
  set_source(cr, kPaper);
  cairo_paint(cr);
  std::vector<Drawn> drawn;
  c.clip_to_view();
  c.box(l.table, {{0, 0, 0, 0}, 0.0, kTable, {}});
  for (const Layer* layer : r.layers) {
    out.label.clear();
    out.rows.clear();
    const int n = layer->draw(c, scene, layer->style);
    drawn.push_back({layer, n,
                     !out.label.empty() ? out.label
                     : layer->legend_fn ? layer->legend_fn(scene)
                                        : layer->legend,
                     out.rows});
    if (info != nullptr) info->layers.push_back({layer->name, n});
  }
  c.reset_clip();
  if (o.decorations) {
    c.clip_to_view();
    c.box(l.table, {kInk, 1.3, {0, 0, 0, 0}, {}});
    c.reset_clip();
    draw_ticks(c, l);
    draw_scale_bar(c, l);
    draw_title(c, l, scene);
    draw_legend(c, l, drawn);
  }
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

// Cairo names each SVG surface after a process-wide counter ("surface1234"), so the same
// picture drawn twice in one process would differ; number them in order of appearance instead.
std::string renumber_svg_surfaces(const std::string& svg) {
  static constexpr std::string_view kPrefix = "surface";
  std::vector<std::string> seen;
  std::string out;
  out.reserve(svg.size());
  std::size_t i = 0;
  while (i < svg.size()) {
    const std::size_t hit = svg.find(kPrefix, i);
    std::size_t digits = hit == std::string::npos ? hit : hit + kPrefix.size();
    while (digits != std::string::npos && digits < svg.size() &&
           std::isdigit(static_cast<unsigned char>(svg[digits]))) {
      ++digits;
    }
    if (hit == std::string::npos) {
      out.append(svg, i, std::string::npos);
      break;
    }
    const std::size_t first_digit = hit + kPrefix.size();
    out.append(svg, i, first_digit - i);
    if (digits > first_digit) {
      const std::string id = svg.substr(first_digit, digits - first_digit);
      auto it = std::find(seen.begin(), seen.end(), id);
      if (it == seen.end()) it = seen.insert(seen.end(), id);
      out += std::to_string(it - seen.begin() + 1);
    }
    i = digits;
  }
  return out;
}

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error(std::string("cannot render (") + what + "): " + cairo_status_to_string(status));
  }
}

}  // namespace

void validate_options(const RenderOptions& o) {
  if (!(std::isfinite(o.fit_px) && o.fit_px >= 0.0 && o.fit_px <= max_picture_side_px)) {
    throw Error("the fitted picture size must be in [0, " + std::to_string(max_picture_side_px) +
                "] px");
  }
  if (!(std::isfinite(o.px_per_mm) && o.px_per_mm > 0.0 && o.px_per_mm <= 20.0)) {
    throw Error("the scale must be in (0, 20] px/mm, got " + number(o.px_per_mm));
  }
  if (o.view_mm) {
    const Box& v = *o.view_mm;
    const bool finite = std::isfinite(v.min.x) && std::isfinite(v.min.y) &&
                        std::isfinite(v.max.x) && std::isfinite(v.max.y);
    if (!finite || !(v.min.x < v.max.x && v.min.y < v.max.y)) {
      throw Error("the view must be a rectangle X0,Y0,X1,Y1 with X0 < X1 and Y0 < Y1");
    }
  }
  const auto& reg = layer_registry();
  for (const std::string& name : o.layers) {
    const auto it =
        std::find_if(reg.begin(), reg.end(), [&](const Layer& l) { return name == l.name; });
    if (it == reg.end()) {
      std::string names;
      for (const Layer& l : reg) names += std::string(names.empty() ? "" : ", ") + l.name;
      throw Error("unknown layer '" + name + "': expected all or a comma-separated list of " +
                  names);
    }
  }
}

PictureGeometry picture_geometry(const map::Bundle& bundle, const RenderOptions& options) {
  validate_options(options);
  if (options.view_kind == ViewKind::samples) {
    const SamplesLayout s = samples_layout(options);
    return {s.width_px, s.height_px, 0.0, {}};
  }
  const Layout l = make_layout(bundle, options);
  return {
      l.width_px,
      l.height_px,
      l.scale,
      {l.view_origin_px.x - l.view.min.x * l.scale, l.view_origin_px.y + l.view.max.y * l.scale}};
}

std::string render_to_bytes(const map::Bundle& bundle, const RenderOptions& options, Format format,
                            RenderInfo* info) {
  const Resolved r = resolve(bundle, options);
  if (info != nullptr) *info = {};
  Layout l;
  SamplesLayout sl;
  if (options.view_kind == ViewKind::samples) {
    sl = samples_layout(options);
    l.width_px = sl.width_px;
    l.height_px = sl.height_px;
  } else {
    l = make_layout(bundle, options);
  }
  std::string bytes;
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface;
  if (format == Format::svg) {
    surface.reset(
        cairo_svg_surface_create_for_stream(append_bytes, &bytes, l.width_px, l.height_px));
    cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
  } else {
    surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, l.width_px, l.height_px));
  }
  check(cairo_surface_status(surface.get()), "surface");
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    if (options.view_kind == ViewKind::samples) {
      draw_samples_view(cr.get(), bundle, options, sl, info);
    } else {
      draw_picture(cr.get(), bundle, options, l, r, info);
    }
    check(cairo_status(cr.get()), "drawing");
  }
  if (format == Format::png) {
    if (!encode_png_rgb24(surface.get(), bytes)) throw Error("cannot render: PNG encoding failed");
  }
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), "finish");
  return format == Format::svg ? renumber_svg_surfaces(bytes) : bytes;
}

void render_to_file(const map::Bundle& bundle, const RenderOptions& options,
                    const std::string& path, RenderInfo* info) {
  const std::optional<Format> format = format_from_path(path);
  if (!format) throw Error("output '" + path + "' must end in .svg or .png");
  const std::string bytes = render_to_bytes(bundle, options, *format, info);

  write_file_atomic(path, bytes);
}

}  // namespace nav::render
