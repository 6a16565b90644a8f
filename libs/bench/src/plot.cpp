#include "nav/bench/plot.hpp"

#if NAV_OFFLINE_TOOLS
#include <cairo.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"

#if defined(NAV_SANITIZED)
// Fontconfig (through Cairo's text) keeps its caches until the process ends, by design;
// LeakSanitizer would report them in every sanitizer-build program that plots. Weak, so that a
// program linking nav::render too (which defines the same suppression) keeps one definition.
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}
#endif

namespace nav::bench {
// The plots need Cairo: offline tools only (nav-bench scaling).
#if NAV_OFFLINE_TOOLS
namespace {

constexpr int kWidth = 900, kHeight = 600;
constexpr double kLeft = 105, kRight = 25, kTop = 45, kBottom = 70;

struct Rgb {
  double r, g, b;
};
constexpr Rgb kColors[] = {{0.12, 0.47, 0.71}, {0.85, 0.37, 0.01}, {0.17, 0.63, 0.17},
                           {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}};

// A value in the largest unit it reaches (`units` largest first, each with its scale), rounded
// to three decimals.
struct Unit {
  double scale;
  const char* name;
};
std::string scaled_label(double v, std::span<const Unit> units) {
  std::size_t i = 0;
  while (i + 1 < units.size() && v < units[i].scale) ++i;
  char text[32];
  std::snprintf(text, sizeof text, "%g%s", std::round(v / units[i].scale * 1000) / 1000,
                units[i].name);
  return text;
}

// Tick label: 1, 20, 500, 1k, 20k, 1M ... (the unit is in the axis title).
std::string tick_label(double v) {
  static constexpr Unit kUnits[] = {{1e9, "G"}, {1e6, "M"}, {1e3, "k"}, {1, ""}};
  return scaled_label(v, kUnits);
}

// Tick label of a duration given in ns, with its unit.
std::string time_label(double ns) {
  static constexpr Unit kUnits[] = {{1e9, " s"}, {1e6, " ms"}, {1e3, " \u00b5s"}, {1, " ns"}};
  return scaled_label(ns, kUnits);
}

// Decade ticks, with 2 and 5 between them when the axis spans fewer than three decades.
std::vector<double> ticks(double lo_exp, double hi_exp) {
  std::vector<double> t;
  const bool minor = hi_exp - lo_exp < 3;
  for (int e = static_cast<int>(lo_exp); e <= static_cast<int>(hi_exp); ++e) {
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !minor) continue;
      const double v = m * std::pow(10.0, e);
      const double lv = std::log10(v);
      if (lv >= lo_exp - 1e-9 && lv <= hi_exp + 1e-9) t.push_back(v);
    }
  }
  return t;
}

void text_at(cairo_t* cr, const std::string& s, double x, double y, double align_x,
             double align_y) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - align_x * e.width, y - e.y_bearing - align_y * e.height);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

void write_plot_png(const Plot& plot, const std::string& path) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Series& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!(s.x[i] > 0 && s.y[i] > 0 && std::isfinite(s.x[i]) && std::isfinite(s.y[i]))) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  }
  if (!(xmin <= xmax)) throw Error("plot '" + plot.title + "': no point to draw");
  for (const HorizontalLine& l : plot.lines) {
    if (l.y > 0) {
      ymin = std::min(ymin, l.y);
      ymax = std::max(ymax, l.y);
    }
  }
  // Axes span whole decades (at least one), so slopes read off the grid.
  const double x0 = std::floor(std::log10(xmin)), y0 = std::floor(std::log10(ymin));
  const double x1 = std::max(x0 + 1, std::ceil(std::log10(xmax)));
  const double y1 = std::max(y0 + 1, std::ceil(std::log10(ymax)));
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + (std::log10(x) - x0) / (x1 - x0) * pw; };
  const auto py = [&](double y) { return kTop + ph - (std::log10(y) - y0) / (y1 - y0) * ph; };

  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, kWidth, kHeight), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()),
                                                             cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Grid and tick labels.
  cairo_set_font_size(cr, 13);
  cairo_set_line_width(cr, 1);
  for (double t : ticks(x0, x1)) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, std::round(px(t)) + 0.5, kTop);
    cairo_line_to(cr, std::round(px(t)) + 0.5, kTop + ph);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text_at(cr, tick_label(t), px(t), kTop + ph + 8, 0.5, 0);
  }
  for (double t : ticks(y0, y1)) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, kLeft, std::round(py(t)) + 0.5);
    cairo_line_to(cr, kLeft + pw, std::round(py(t)) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text_at(cr, plot.y_is_time_ns ? time_label(t) : tick_label(t), kLeft - 8, py(t), 1, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, kLeft + 0.5, kTop + 0.5, pw, ph);
  cairo_stroke(cr);

  // Titles.
  cairo_set_font_size(cr, 17);
  text_at(cr, plot.title, kLeft + pw / 2, 14, 0.5, 0);
  cairo_set_font_size(cr, 14);
  text_at(cr, plot.x_title + "  (log scale)", kLeft + pw / 2, kHeight - 26, 0.5, 0);
  cairo_save(cr);
  cairo_translate(cr, 22, kTop + ph / 2);
  cairo_rotate(cr, -M_PI / 2);
  text_at(cr, plot.y_title + "  (log scale)", 0, 0, 0.5, 0.5);
  cairo_restore(cr);

  // Budget lines.
  cairo_rectangle(cr, kLeft, kTop, pw, ph);
  cairo_clip(cr);
  for (const HorizontalLine& l : plot.lines) {
    if (!(l.y > 0)) continue;
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, kLeft, py(l.y));
    cairo_line_to(cr, kLeft + pw, py(l.y));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_font_size(cr, 13);
    text_at(cr, l.label, kLeft + pw - 6, py(l.y) - 4, 1, 1);
  }

  // Series: lines through the points, a dot at each.
  std::size_t k = 0;
  for (const Series& s : plot.series) {
    const Rgb c = kColors[k++ % std::size(kColors)];
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 2);
    bool started = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!(s.x[i] > 0 && s.y[i] > 0)) continue;
      if (started) {
        cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
      } else {
        cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
        started = true;
      }
    }
    cairo_stroke(cr);
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!(s.x[i] > 0 && s.y[i] > 0)) continue;
      cairo_arc(cr, px(s.x[i]), py(s.y[i]), 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  cairo_reset_clip(cr);

  // Legend, top left inside the plot.
  cairo_set_font_size(cr, 13);
  double ly = kTop + 12;
  k = 0;
  for (const Series& s : plot.series) {
    const Rgb c = kColors[k++ % std::size(kColors)];
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, kLeft + 12, ly - 5, 18, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, s.name, kLeft + 38, ly, 0, 0.5);
    ly += 20;
  }

  cairo_surface_flush(surface.get());
  std::string png;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  if (cairo_surface_write_to_png_stream(surface.get(), append, &png) != CAIRO_STATUS_SUCCESS) {
    throw Error("cannot write '" + path + "': PNG encoding failed");
  }
  write_file_atomic(path, png);
}

#endif

}  // namespace nav::bench
