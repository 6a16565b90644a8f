// nav::render: every layer of every bundled map drawn as SVG (shapes counted per layer) and PNG
// (pixels read back at known obstacle and free points), determinism, atomic writes, and the
// nav-render command line.

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>

#include "nav/cli/nav_render.hpp"
#include "nav/collision/free_distance.hpp"
#include "nav/collision/world.hpp"
#include "nav/core/error.hpp"
#include "nav/dwa/controller.hpp"
#include "nav/dwa/docking.hpp"
#include "nav/geometry/polygon.hpp"
#include "nav/map/build.hpp"
#include "nav/map/bundle.hpp"
#include "nav/map/load.hpp"
#include "nav/planning/artefacts.hpp"
#include "nav/planning/nav_function.hpp"
#include "nav/planning/path_planner.hpp"
#include "nav/render/render.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace nav;
using geometry::Vec2;

namespace {

std::vector<std::string> map_names() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(test::source_path("maps"))) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Bundles are built once per map and shared by the tests.
const map::Bundle& bundle_of(const std::string& name) {
  static std::map<std::string, map::Bundle> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const std::string path = test::source_path("maps/" + name + ".yaml");
    map::Bundle b = map::build_bundle(map::load_map_file(path), path, test::read_file(path));
    planning::add_planning_artefacts(b);  // graphs and NF grids, as nav-map build writes them
    it = cache.emplace(name, std::move(b)).first;
  }
  return it->second;
}

// ---- a tiny SVG reader: checks that tags nest and counts elements of the drawing (outside
// <defs>, where Cairo keeps glyph outlines, and outside clip paths).

struct SvgCounts {
  std::string error;  // "" when the document is well formed
  std::map<std::string, int> drawn;
};

SvgCounts scan_svg(const std::string& svg) {
  SvgCounts out;
  std::vector<std::string> open;
  int hidden = 0;  // depth inside defs/clipPath/symbol
  std::size_t i = 0;
  bool saw_root = false;
  while ((i = svg.find('<', i)) != std::string::npos) {
    const std::size_t end = svg.find('>', i);
    if (end == std::string::npos) {
      out.error = "unterminated tag at " + std::to_string(i);
      return out;
    }
    const std::string tag = svg.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) {
        out.error =
            "</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">");
        return out;
      }
      if (name == "defs" || name == "clipPath" || name == "symbol") --hidden;
      open.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (open.empty()) {
      if (saw_root || name != "svg") {
        out.error = "<" + name + "> outside the root <svg>";
        return out;
      }
      saw_root = true;
    }
    const bool self_closing = tag.back() == '/';
    if (hidden == 0) ++out.drawn[name];
    if (!self_closing) {
      if (name == "defs" || name == "clipPath" || name == "symbol") ++hidden;
      open.push_back(name);
    }
  }
  if (!saw_root) out.error = "no <svg> element";
  if (!open.empty()) out.error = "<" + open.back() + "> never closed";
  return out;
}

// ---- PNG read back with Cairo.

struct Image {
  std::shared_ptr<cairo_surface_t> surface;
  int width = 0, height = 0;
  struct Rgb {
    int r, g, b;
  };
  Rgb at(Vec2 device) const {
    const int x = static_cast<int>(std::floor(device.x)),
              y = static_cast<int>(std::floor(device.y));
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    std::uint32_t px;
    std::memcpy(&px, data + y * stride + x * 4, 4);
    return {static_cast<int>((px >> 16) & 0xff), static_cast<int>((px >> 8) & 0xff),
            static_cast<int>(px & 0xff)};
  }
};

Image decode_png(const std::string& bytes) {
  struct Reader {
    const std::string* bytes;
    std::size_t at = 0;
  } reader{&bytes};
  auto read = [](void* closure, unsigned char* data, unsigned int length) {
    auto* r = static_cast<Reader*>(closure);
    if (r->at + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(data, r->bytes->data() + r->at, length);
    r->at += length;
    return CAIRO_STATUS_SUCCESS;
  };
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read, &reader);
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  return {std::shared_ptr<cairo_surface_t>(s, cairo_surface_destroy),
          cairo_image_surface_get_width(s), cairo_image_surface_get_height(s)};
}

bool near(Image::Rgb c, unsigned hex, int tol = 2) {
  return std::abs(c.r - static_cast<int>((hex >> 16) & 0xff)) <= tol &&
         std::abs(c.g - static_cast<int>((hex >> 8) & 0xff)) <= tol &&
         std::abs(c.b - static_cast<int>(hex & 0xff)) <= tol;
}

// Colours of docs/render.md that the tests rely on.
constexpr unsigned kObstacleFill = 0x566070;
constexpr unsigned kTableColour = 0xf7f5ef;
constexpr unsigned kExpandedColour = 0xe63946;

render::RenderOptions bare(std::vector<std::string> layers, double px_per_mm = 0.3) {
  render::RenderOptions o;
  o.layers = std::move(layers);
  o.decorations = false;
  o.px_per_mm = px_per_mm;
  return o;
}

int body_paths(const std::string& svg) {
  const SvgCounts c = scan_svg(svg);
  EXPECT_EQ(c.error, "");
  const auto it = c.drawn.find("path");
  return it == c.drawn.end() ? 0 : it->second;
}

int glyphs(const std::string& svg) {
  const SvgCounts c = scan_svg(svg);
  const auto it = c.drawn.find("use");
  return it == c.drawn.end() ? 0 : it->second;
}

bool visible(const render::PictureGeometry& g, const geometry::ExpandedElement& e) {
  geometry::Box box;
  if (e.kind == geometry::ExpandedElement::Kind::arc) {
    for (int i = 0; i <= 64; ++i) {
      const double a = e.start_angle_rad + e.sweep_rad * i / 64.0;
      box.add(e.center + Vec2{std::cos(a), std::sin(a)} * e.radius_mm);
    }
  } else {
    box.add(e.a);
    box.add(e.b);
  }
  const Vec2 lo = g.to_device({box.min.x, box.max.y}), hi = g.to_device({box.max.x, box.min.y});
  return hi.x >= 0 && lo.x <= g.width_px && hi.y >= 0 && lo.y <= g.height_px;
}

// Where two byte strings first differ (a readable failure instead of two whole pictures).
std::string difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  return "differ at byte " + std::to_string(i) + ": ..." + a.substr(i, 40) + " vs ..." +
         b.substr(i, 40);
}

class RenderMap : public ::testing::TestWithParam<std::string> {};

// Each layer alone: one <path> per item (the table background is the one extra path).
TEST_P(RenderMap, SvgHasOneShapePerItemOfEveryLayer) {
  const map::Bundle& b = bundle_of(GetParam());
  for (const map::ShapeGeometry& shape : b.shapes) {
    int obstacles = 0, pieces = 0, elements = 0;
    std::size_t name_chars = 0, goal_chars = 0;
    for (const map::ObstacleGeometry& o : b.obstacles) {
      if (o.border) continue;
      ++obstacles;
      pieces += static_cast<int>(o.pieces.size());
      name_chars += o.name.size();
    }
    // Cairo leaves out what falls outside the picture: the far sides of the table borders.
    const render::PictureGeometry picture = render::picture_geometry(b, bare({}));
    for (const map::ExpandedPieceRef& p : shape.pieces) {
      for (const geometry::ExpandedElement& e : p.expanded.elements) {
        elements += visible(picture, e) ? 1 : 0;
      }
    }
    for (const map::Goal& g : b.map.goals) goal_chars += g.name.size();
    const int expanded = static_cast<int>(shape.pieces.size());
    const int goals = static_cast<int>(b.map.goals.size());
    // Tangent graph: an edge when it meets the picture, a node when it lies in it.
    const planning::TangentGraph graph = planning::load_tangent_graph(b, shape.shape);
    const geometry::Box shown{{-picture.world_origin_px.x / picture.px_per_mm,
                               (picture.world_origin_px.y - picture.height_px) / picture.px_per_mm},
                              {(picture.width_px - picture.world_origin_px.x) / picture.px_per_mm,
                               picture.world_origin_px.y / picture.px_per_mm}};
    int graph_items = 0;
    for (const auto& [i, j] : graph.edges) {
      const Vec2 p = graph.nodes[static_cast<std::size_t>(i)].position;
      const Vec2 q = graph.nodes[static_cast<std::size_t>(j)].position;
      bool meets = shown.contains(p) || shown.contains(q);
      for (int k = 1; k < 400 && !meets; ++k) meets = shown.contains(p + (q - p) * (k / 400.0));
      graph_items += meets ? 1 : 0;
    }
    for (const planning::GraphNode& n : graph.nodes) graph_items += shown.contains(n.position);
    // Layers whose inputs are absent (no --goal, --from/--to, --trajectory, collision view)
    // draw nothing.
    const std::map<std::string, int> expected = {{"nf", 0},
                                                 {"obstacles", obstacles},
                                                 {"pieces", pieces},
                                                 {"boxes", expanded},
                                                 {"circumscribed", expanded},
                                                 {"expanded", elements},
                                                 {"graph", graph_items},
                                                 {"trajectory", 0},
                                                 {"path", 0},
                                                 {"robot", 2 * goals},
                                                 {"goals", 2 * goals},
                                                 {"names", 0},
                                                 {"arc", 0}};
    ASSERT_EQ(expected.size(), render::available_layers().size());
    for (const auto& [layer, count] : expected) {
      render::RenderOptions o = bare({layer});
      o.shape = shape.shape;
      const std::string svg = render::render_to_bytes(b, o, render::Format::svg);
      EXPECT_EQ(body_paths(svg), 1 + count) << GetParam() << " " << shape.shape << " " << layer;
      if (layer == "names") {
        EXPECT_EQ(glyphs(svg), static_cast<int>(name_chars));
      }
      if (layer == "goals") {
        EXPECT_EQ(glyphs(svg), static_cast<int>(goal_chars));
      }
    }
  }
}

TEST_P(RenderMap, EveryLayerWithDecorationsIsWellFormedInBothFormats) {
  const map::Bundle& b = bundle_of(GetParam());
  for (const render::LayerInfo& layer : render::available_layers()) {
    render::RenderOptions o;
    o.layers = {layer.name};
    const std::string svg = render::render_to_bytes(b, o, render::Format::svg);
    EXPECT_EQ(scan_svg(svg).error, "") << layer.name;
    const std::string png = render::render_to_bytes(b, o, render::Format::png);
    const Image img = decode_png(png);
    const render::PictureGeometry g = render::picture_geometry(b, o);
    EXPECT_EQ(img.width, g.width_px);
    EXPECT_EQ(img.height, g.height_px);
  }
  render::RenderOptions all;
  for (const render::LayerInfo& layer : render::available_layers())
    all.layers.push_back(layer.name);
  const SvgCounts c = scan_svg(render::render_to_bytes(b, all, render::Format::svg));
  EXPECT_EQ(c.error, "");
  EXPECT_GT(c.drawn.at("path"), 10);
}

// Obstacles alone: points well inside an obstacle have its fill colour, points well outside
// every obstacle the table's; every point of a 20 mm grid over the table is checked.
TEST_P(RenderMap, PngObstacleInteriorsHaveTheObstacleColourAndFreePointsDoNot) {
  const map::Bundle& b = bundle_of(GetParam());
  const render::RenderOptions o = bare({"obstacles"});
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  const render::PictureGeometry g = render::picture_geometry(b, o);
  const double margin_mm = 3.0 / g.px_per_mm;  // antialiased edges and the outline
  int inside = 0, outside = 0;
  for (double y = 10; y < b.map.table.height_mm; y += 20) {
    for (double x = 10; x < b.map.table.width_mm; x += 20) {
      const Vec2 p{x, y};
      bool in = false, near_edge = false;
      for (const map::ObstacleGeometry& ob : b.obstacles) {
        if (ob.border) continue;
        const double d = geometry::distance_to_boundary(ob.polygon, p);
        near_edge = near_edge || d < margin_mm;
        in = in || geometry::locate(ob.polygon, p) == geometry::Side::inside;
      }
      if (near_edge) continue;
      const Image::Rgb c = img.at(g.to_device(p));
      if (in) {
        EXPECT_TRUE(near(c, kObstacleFill)) << "(" << x << ", " << y << ")";
        ++inside;
      } else {
        EXPECT_TRUE(near(c, kTableColour)) << "(" << x << ", " << y << ")";
        ++outside;
      }
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(outside, 1000);
}

// The default picture (every default layer but the names, which sit on the pieces): piece
// centroids are obstacle-coloured; goals and points outside every expanded shape are not.
TEST_P(RenderMap, PngDefaultViewKeepsInteriorsAndFreePointsApart) {
  const map::Bundle& b = bundle_of(GetParam());
  render::RenderOptions o;
  for (const std::string& l : render::default_layers()) {
    if (l != "names") o.layers.push_back(l);
  }
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  const render::PictureGeometry g = render::picture_geometry(b, o);
  for (const map::ObstacleGeometry& ob : b.obstacles) {
    if (ob.border) continue;
    for (const geometry::Polygon& piece : ob.pieces) {
      Vec2 c;
      double a2 = 0;
      for (std::size_t i = 0; i < piece.size(); ++i) {
        const double w = geometry::cross(piece[i], piece[(i + 1) % piece.size()]);
        a2 += w;
        c += (piece[i] + piece[(i + 1) % piece.size()]) * w;
      }
      c = c / (3 * a2);
      if (geometry::distance_to_boundary(piece, c) < 4.0 / g.px_per_mm) continue;  // slivers
      EXPECT_TRUE(near(img.at(g.to_device(c)), kObstacleFill)) << ob.name;
    }
  }
  const map::ShapeGeometry& shape = *b.find_shape("default");
  int free_points = 0;
  for (double y = 15; y < b.map.table.height_mm; y += 30) {
    for (double x = 15; x < b.map.table.width_mm; x += 30) {
      bool blocked = false;
      for (const auto& p : shape.pieces)
        blocked = blocked || geometry::inside_expanded(p.expanded, {x, y});
      if (blocked) continue;
      EXPECT_FALSE(near(img.at(g.to_device({x, y})), kObstacleFill, 12)) << x << ", " << y;
      ++free_points;
    }
  }
  for (const map::Goal& goal : b.map.goals) {
    EXPECT_FALSE(near(img.at(g.to_device(goal.pose.position())), kObstacleFill, 12)) << goal.name;
  }
  EXPECT_GT(free_points, 0);
}

// Exact shapes at 1 px/mm: the middle of every arc and segment lies under the expanded stroke
// (an arc drawn as a chord would miss its middle by r(1 - cos(sweep/2))).
TEST_P(RenderMap, PngExpandedStrokesFollowTheExactArcs) {
  const map::Bundle& b = bundle_of(GetParam());
  const render::RenderOptions o = bare({"expanded"}, 1.0);
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  const render::PictureGeometry g = render::picture_geometry(b, o);
  int checked = 0;
  for (const map::ExpandedPieceRef& p : b.find_shape("default")->pieces) {
    for (const geometry::ExpandedElement& e : p.expanded.elements) {
      Vec2 mid;
      if (e.kind == geometry::ExpandedElement::Kind::arc) {
        const double a = e.start_angle_rad + e.sweep_rad / 2;
        mid = e.center + Vec2{std::cos(a), std::sin(a)} * e.radius_mm;
        if (e.radius_mm * (1 - std::cos(e.sweep_rad / 2)) < 4.0) continue;  // chord ~ arc
      } else {
        if (geometry::distance(e.a, e.b) < 10.0) continue;
        mid = (e.a + e.b) / 2;
      }
      const Vec2 d = g.to_device(mid);
      if (d.x < 1 || d.y < 1 || d.x >= img.width - 1 || d.y >= img.height - 1) continue;
      EXPECT_TRUE(near(img.at(d), kExpandedColour, 40)) << p.obstacle << "/" << p.piece;
      ++checked;
    }
  }
  EXPECT_GT(checked, 4);
}

TEST_P(RenderMap, SameInputsGiveTheSameBytes) {
  const map::Bundle& b = bundle_of(GetParam());
  render::RenderOptions o;
  o.layers = {"goals", "obstacles", "names", "expanded"};
  for (const render::Format f : {render::Format::svg, render::Format::png}) {
    const std::string first = render::render_to_bytes(b, o, f);
    EXPECT_EQ(difference(render::render_to_bytes(b, o, f), first), "") << render::to_string(f);
    render::RenderOptions reordered = o;
    std::reverse(reordered.layers.begin(), reordered.layers.end());
    EXPECT_EQ(difference(render::render_to_bytes(b, reordered, f), first), "")
        << "layer order matters";
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, RenderMap, ::testing::ValuesIn(map_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string n = p.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(Render, RobotAtPosesDrawsOneOutlineAndFulcrumEach) {
  const map::Bundle& b = bundle_of("eurobot");
  render::RenderOptions o = bare({"robot"});
  o.robots = {{{500, 500, 0.3}, ""}, {{1500, 600, 1.0}, "arm_open"}, {{2500, 700, -2.0}, ""}};
  EXPECT_EQ(body_paths(render::render_to_bytes(b, o, render::Format::svg)), 1 + 2 * 3);
  // The robot's interior is tinted at its pose, beyond the fulcrum dot.
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  const render::PictureGeometry g = render::picture_geometry(b, o);
  EXPECT_FALSE(near(img.at(g.to_device({560, 520})), kTableColour));
  EXPECT_TRUE(near(img.at(g.to_device({1000, 1500})), kTableColour));
}

TEST(Render, BadOptionsAreErrors) {
  const map::Bundle& b = bundle_of("eurobot");
  auto message = [&](const render::RenderOptions& o) -> std::string {
    try {
      render::render_to_bytes(b, o, render::Format::png);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  render::RenderOptions o;
  o.shape = "wings";
  EXPECT_EQ(message(o), "unknown robot shape 'wings': the bundle has default, arm_open");
  o = {};
  o.robots = {{{0, 0, 0}, "wings"}};
  EXPECT_EQ(message(o), "unknown robot shape 'wings': the bundle has default, arm_open");
  o = {};
  o.layers = {"obstacles", "nope"};
  EXPECT_EQ(message(o),
            "unknown layer 'nope': expected all or a comma-separated list of nf, obstacles, "
            "pieces, boxes, circumscribed, expanded, graph, trajectory, path, robot, goals, names, "
            "arc");
  o = {};
  o.layers = {"nf"};
  o.goal = "nowhere";
  EXPECT_EQ(message(o).substr(0, 34), "unknown goal 'nowhere': the map ha");
  o = {};
  o.view_kind = render::ViewKind::samples;
  EXPECT_EQ(message(o).substr(0, 36), "the samples view needs --goal NAME (");
  o.goal = "target";
  o.sampling = "spiral";
  EXPECT_NE(message(o).find("--sampling 'spiral'"), std::string::npos);
  o = {};
  o.px_per_mm = 0.0;
  EXPECT_EQ(message(o), "the scale must be in (0, 20] px/mm, got 0");
  o.px_per_mm = 6.0;
  EXPECT_NE(message(o).find("lower --px-per-mm"), std::string::npos);
}

TEST(Render, FormatFollowsTheExtension) {
  EXPECT_EQ(render::format_from_path("a/b.svg"), render::Format::svg);
  EXPECT_EQ(render::format_from_path("B.PNG"), render::Format::png);
  EXPECT_EQ(render::format_from_path("b.jpg"), std::nullopt);
  EXPECT_EQ(render::format_from_path("png"), std::nullopt);
  EXPECT_EQ(render::format_from_path("dir.svg/out"), std::nullopt);
}

class RenderFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<test::ScratchDir>(
        "tablenav-render-" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    root_ = scratch_->path();
  }
  void TearDown() override { scratch_.reset(); }
  std::vector<std::string> listing() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(root_)) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }
  std::unique_ptr<test::ScratchDir> scratch_;
  fs::path root_;
};

TEST_F(RenderFiles, WritesTheFileAndReplacesAnOldOne) {
  const map::Bundle& b = bundle_of("u-trap");
  const fs::path out = root_ / "u.png";
  { std::ofstream(out) << "old"; }
  render::render_to_file(b, {}, out.string());
  EXPECT_EQ(test::read_file(out), render::render_to_bytes(b, {}, render::Format::png));
  EXPECT_EQ(listing(), std::vector<std::string>{"u.png"});
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::others_read, fs::perms::others_read);
}

TEST_F(RenderFiles, AFailedWriteLeavesNoFile) {
  const map::Bundle& b = bundle_of("u-trap");
  fs::create_directories(root_ / "taken.svg" / "inside");  // rename cannot replace a directory
  EXPECT_THROW(render::render_to_file(b, {}, (root_ / "taken.svg").string()), Error);
  EXPECT_EQ(listing(), std::vector<std::string>{"taken.svg"});
  EXPECT_THROW(render::render_to_file(b, {}, (root_ / "missing" / "a.svg").string()), Error);
  render::RenderOptions bad;
  bad.layers = {"nope"};
  EXPECT_THROW(render::render_to_file(b, bad, (root_ / "a.svg").string()), Error);
  EXPECT_EQ(listing(), std::vector<std::string>{"taken.svg"});
}

// ---- the command line

int run(std::vector<std::string> args, std::string* out_text = nullptr,
        std::string* err_text = nullptr) {
  args.insert(args.begin(), "nav-render");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int rc = cli::nav_render_main(static_cast<int>(argv.size()), argv.data(), out, err);
  if (out_text != nullptr) *out_text = out.str();
  if (err_text != nullptr) *err_text = err.str();
  return rc;
}

TEST_F(RenderFiles, CliRendersABundle) {
  const fs::path bundle = root_ / "bundle";
  map::write_bundle(bundle_of("eurobot"), bundle.string());
  const fs::path png = root_ / "e.png", svg = root_ / "e.svg";
  std::string out, err;
  EXPECT_EQ(run({bundle.string(), "-o", png.string(), "--layers", "all", "--robot-at", "500,500,45",
                 "--robot-at", "2500,1500,-90", "--shape", "arm_open"},
                &out, &err),
            0)
      << err;
  EXPECT_EQ(out, "wrote " + png.string() + "\n");
  EXPECT_EQ(test::read_file(png).substr(1, 3), "PNG");
  EXPECT_EQ(run({bundle.string(), "-o", svg.string(), "--layers", "obstacles,robot", "--bare",
                 "--robot-at", "500,500,45"}),
            0);
  EXPECT_EQ(body_paths(test::read_file(svg)), 1 + 14 + 2);
}

TEST_F(RenderFiles, CliReportsACorruptBundleAsReadBundleDoes) {
  const fs::path bundle = root_ / "bundle";
  map::write_bundle(bundle_of("eurobot"), bundle.string());
  std::string geometry = test::read_file(bundle / "geometry.json");
  geometry[geometry.size() / 2] = geometry[geometry.size() / 2] == '1' ? '2' : '1';
  { std::ofstream(bundle / "geometry.json", std::ios::binary | std::ios::trunc) << geometry; }
  std::string expected;
  try {
    map::read_bundle(bundle.string());
  } catch (const Error& e) {
    expected = e.what();
  }
  ASSERT_NE(expected, "");
  std::string err;
  EXPECT_EQ(run({bundle.string(), "-o", (root_ / "x.png").string()}, nullptr, &err), 2);
  EXPECT_EQ(err, expected + "\n");
  EXPECT_FALSE(fs::exists(root_ / "x.png"));
}

// ---- planning, run and view layers

constexpr unsigned kPathColour = 0xff006e;
constexpr unsigned kUnreachable = 0xd3cfc6;
constexpr unsigned kContactColour = 0xff1a1a;
constexpr unsigned kChosenColour = 0xffbe0b;

int count_of(const render::RenderInfo& info, const std::string& layer) {
  for (const auto& l : info.layers) {
    if (l.layer == layer) return l.count;
  }
  return -1;
}

// The NF of every goal: one contour path per level that some pair of neighbouring finite cells
// straddles, over one colour map; +inf cells have their own colour, reachable ones the ramp.
TEST_P(RenderMap, NfLayerDrawsTheGridWithContoursAndUnreachableCells) {
  const map::Bundle& b = bundle_of(GetParam());
  const map::Goal& goal = b.map.goals.front();
  const map::NavGrid& grid = *b.find_nav_grid(goal.name, "default");
  double top = 0.0;
  for (float v : grid.values) {
    if (std::isfinite(v)) top = std::max(top, static_cast<double>(v));
  }
  // The documented step: the smallest 1, 2, 2.5, 5 x 10^k at least top / 12.
  double step = std::pow(10.0, std::floor(std::log10(top / 12.0)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * step >= top / 12.0 * (1 - 1e-12)) {
      step *= m;
      break;
    }
  }
  int levels = 0;
  for (int k = 1; k * step <= top; ++k) {
    const double level = k * step;
    bool found = false;
    for (int iy = 0; iy + 1 < grid.height && !found; ++iy) {
      for (int ix = 0; ix + 1 < grid.width && !found; ++ix) {
        const double v[4] = {grid.at(ix, iy), grid.at(ix + 1, iy), grid.at(ix + 1, iy + 1),
                             grid.at(ix, iy + 1)};
        if (!std::all_of(v, v + 4, [](double x) { return std::isfinite(x); })) continue;
        for (int e = 0; e < 4; ++e) found = found || ((v[e] < level) != (v[(e + 1) % 4] < level));
      }
    }
    levels += found ? 1 : 0;
  }
  render::RenderOptions o = bare({"nf"});
  o.goal = goal.name;
  render::RenderInfo info;
  const std::string svg = render::render_to_bytes(b, o, render::Format::svg, &info);
  EXPECT_EQ(scan_svg(svg).error, "");
  EXPECT_GT(levels, 3);
  EXPECT_EQ(count_of(info, "nf"), levels);
  EXPECT_EQ(body_paths(svg), 1 + 1 + levels) << "background, colour map, one path per level";

  o.layers = {"nf", "obstacles"};
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  const render::PictureGeometry g = render::picture_geometry(b, o);
  int unreachable = 0, reachable = 0;
  for (int iy = 2; iy + 2 < grid.height; iy += 3) {
    for (int ix = 2; ix + 2 < grid.width; ix += 3) {
      bool all_inf = true, all_finite = true;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const bool f = std::isfinite(grid.at(ix + dx, iy + dy));
          all_inf = all_inf && !f;
          all_finite = all_finite && f;
        }
      }
      const Vec2 c =
          grid.origin_mm + Vec2{(ix + 0.5) * grid.resolution_mm, (iy + 0.5) * grid.resolution_mm};
      if (c.x > b.map.table.width_mm - 5 || c.y > b.map.table.height_mm - 5) continue;
      bool near_obstacle = false, in_obstacle = false;
      for (const map::ObstacleGeometry& ob : b.obstacles) {
        if (ob.border) continue;
        near_obstacle = near_obstacle || geometry::distance_to_boundary(ob.polygon, c) < 12.0;
        in_obstacle = in_obstacle || geometry::locate(ob.polygon, c) == geometry::Side::inside;
      }
      if (near_obstacle) continue;
      const Image::Rgb px = img.at(g.to_device(c));
      if (in_obstacle) {
        EXPECT_TRUE(near(px, kObstacleFill)) << c.x << ", " << c.y;
      } else if (all_inf) {
        EXPECT_TRUE(near(px, kUnreachable, 3)) << c.x << ", " << c.y;
        ++unreachable;
      } else if (all_finite) {
        EXPECT_FALSE(near(px, kUnreachable, 6)) << c.x << ", " << c.y;
        EXPECT_FALSE(near(px, kTableColour, 6)) << c.x << ", " << c.y;
        EXPECT_FALSE(near(px, kObstacleFill, 12)) << c.x << ", " << c.y;
        ++reachable;
      }
    }
  }
  EXPECT_GT(unreachable, 5);
  EXPECT_GT(reachable, 50);
}

// The path between the first two goals: one polyline and a dot per waypoint, PathPlanner's.
TEST_P(RenderMap, PathLayerDrawsThePlannersPath) {
  const map::Bundle& b = bundle_of(GetParam());
  ASSERT_GE(b.map.goals.size(), 2u);
  const Vec2 from = b.map.goals[0].pose.position(), to = b.map.goals[1].pose.position();
  const planning::TangentGraph graph = planning::load_tangent_graph(b, "default");
  planning::PathPlanner planner(graph, b.find_shape("default")->radius_mm);
  const planning::PathResult path = planner.plan(from, to);
  ASSERT_TRUE(path) << GetParam();
  const std::vector<Vec2> waypoints(path.waypoints.begin(), path.waypoints.end());
  render::RenderOptions o = bare({"path"});
  o.from = from;
  o.to = to;
  EXPECT_EQ(body_paths(render::render_to_bytes(b, o, render::Format::svg)),
            1 + 1 + static_cast<int>(waypoints.size()));
  o.px_per_mm = 1.0;
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  const render::PictureGeometry g = render::picture_geometry(b, o);
  int checked = 0;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    if (geometry::distance(waypoints[i], waypoints[i + 1]) < 40.0) continue;
    EXPECT_TRUE(near(img.at(g.to_device((waypoints[i] + waypoints[i + 1]) / 2)), kPathColour, 30));
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// With a heading at --to the path layer draws the docking approach (docs/docking.md): for a
// goal 35 mm in front of the totem, the pre-dock outline, the approach and the outline at the
// goal, the path led to the pre-dock pose; inside the totem, only the outline at the goal; in
// the open, nothing more than the path.
TEST(RenderDocking, PathLayerDrawsTheApproachOrWhyThereIsNone) {
  const map::Bundle& b = bundle_of("eurobot");
  render::RenderOptions o = bare({"path"});
  o.from = Vec2{300, 1000};
  const auto count = [&](Vec2 to, std::optional<double> heading) -> int {
    o.to = to;
    o.to_heading_rad = heading;
    render::RenderInfo info;
    render::render_to_bytes(b, o, render::Format::svg, &info);
    return info.layers.at(0).count;
  };
  const geometry::Pose goal{1500, 1200, -std::numbers::pi / 2};
  const dwa::DockPlan plan = dwa::plan_dock(
      collision::make_collision_world(b, "default", collision::kDefaultSafetyMargin_mm),
      collision::make_collision_world(b, "default", dwa::kDefaultDockMargin_mm), goal, *o.from,
      true, b.obstacles);
  ASSERT_TRUE(plan.needed());
  const planning::TangentGraph graph = planning::load_tangent_graph(b, "default");
  planning::PathPlanner planner(graph, b.find_shape("default")->radius_mm);
  const planning::PathResult to_predock = planner.plan(*o.from, plan.predock.position());
  ASSERT_TRUE(to_predock);
  // The path to the pre-dock pose; the pre-dock outline, the approach, its dot; the goal's.
  EXPECT_EQ(count(goal.position(), goal.theta_rad),
            1 + static_cast<int>(to_predock.waypoints.size()) + 3 + 1);
  // Inside the totem: the path as without a heading, and the outline at the goal (red).
  EXPECT_EQ(count({1500, 900}, 0.0), count({1500, 900}, std::nullopt) + 1);
  // In the open: none needed, the outline at the goal.
  EXPECT_EQ(count({700, 1250}, 0.0), count({700, 1250}, std::nullopt) + 1);
}

// The collision view: its contact is free_distance_along's, and the picture shows it there.
TEST_P(RenderMap, CollisionViewShowsTheCheckersContact) {
  const map::Bundle& b = bundle_of(GetParam());
  const collision::CollisionWorld world = collision::make_collision_world(b, "default");
  int contacts = 0;
  for (const map::Goal& goal : b.map.goals) {
    for (const auto& [vl, vr] : {std::pair{300.0, 300.0}, std::pair{250.0, 350.0}}) {
      render::RenderOptions o;
      o.view_kind = render::ViewKind::collision;
      o.probe_pose = goal.pose;
      o.wheel_left_mm_s = vl;
      o.wheel_right_mm_s = vr;
      o.fit_px = 700;
      o.decorations = false;  // the table frame would cross contacts on the walls
      const collision::Motion m =
          collision::motion_from_wheel_speeds(goal.pose, vl, vr, b.map.robot.wheel_base_mm);
      render::RenderInfo info;
      const std::string svg = render::render_to_bytes(b, o, render::Format::svg, &info);
      EXPECT_EQ(scan_svg(svg).error, "");
      ASSERT_TRUE(info.collision.has_value());
      const render::CollisionViewInfo& c = *info.collision;
      const collision::CollisionResult ref =
          collision::free_distance_along(world, m, c.max_progress);
      EXPECT_EQ(c.status, collision::to_string(ref.status));
      EXPECT_EQ(c.progress, ref.progress);
      EXPECT_EQ(c.contact, ref.status == collision::CollisionStatus::contact);
      if (!c.contact) continue;
      ++contacts;
      EXPECT_EQ(c.contact_point_mm.x, ref.contact.point_mm.x);
      EXPECT_EQ(c.contact_point_mm.y, ref.contact.point_mm.y);
      EXPECT_EQ(c.obstacle, ref.contact.obstacle);
      EXPECT_GT(c.boxes_kept, 0);
      EXPECT_GT(c.elements_crossed, 0);
      EXPECT_EQ(count_of(info, "arc"), c.boxes_kept + 4 + (c.progress > 0 ? 1 : 0) +
                                           (c.progress < c.max_progress ? 1 : 0) +
                                           2 * c.elements_crossed + 1 + 1);
      const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
      const render::PictureGeometry g = render::picture_geometry(b, o);
      EXPECT_TRUE(near(img.at(g.to_device(c.contact_point_mm)), kContactColour, 12))
          << goal.name << " " << vl << "," << vr;
    }
  }
  EXPECT_GT(contacts, 0) << GetParam();
}

// The samples view: each panel is the controller's cycle, one shape per sample.
TEST_P(RenderMap, SamplesViewDrawsEveryExaminedSample) {
  const map::Bundle& b = bundle_of(GetParam());
  const map::Goal& goal = b.map.goals.back();
  const geometry::Pose pose = b.map.goals.front().pose;
  const map::Robot& robot = b.map.robot;
  render::RenderOptions o;
  o.view_kind = render::ViewKind::samples;
  o.probe_pose = pose;
  o.wheel_left_mm_s = 120;
  o.wheel_right_mm_s = 160;
  o.goal = goal.name;
  o.decorations = false;
  render::RenderInfo info;
  const std::string svg = render::render_to_bytes(b, o, render::Format::svg, &info);
  EXPECT_EQ(scan_svg(svg).error, "");
  ASSERT_EQ(info.panels.size(), 4u);

  // The same cycle, independently: the world nav-run checks (grown by its default margin),
  // limits, the waypoint towards the goal as nav-run switches it.
  const collision::CollisionWorld world =
      collision::make_collision_world(b, "default", collision::kDefaultSafetyMargin_mm);
  const planning::TangentGraph graph = planning::load_tangent_graph(b, "default");
  planning::PathPlanner planner(graph, b.find_shape("default")->radius_mm);
  const planning::PathResult path = planner.plan(pose.position(), goal.pose.position());
  int expected_paths = 0;  // (the white background is a <rect>)
  for (const render::SamplesPanelInfo& panel : info.panels) {
    dwa::ControllerParams params;
    params.sampler.kind = *dwa::parse_sampler_kind(panel.sampler);
    params.turn_first_threshold_rad = std::numeric_limits<double>::infinity();
    dwa::Controller controller(world,
                               {robot.wheel_base_mm,
                                {robot.max_wheel_speed_mm_s, robot.max_wheel_accel_mm_s2},
                                robot.cycle_s},
                               params);
    dwa::CycleInput in;
    in.pose = pose;
    in.measured = {120, 160};
    const std::size_t target = path && path.waypoints.size() > 1
                                   ? planning::next_waypoint(path.waypoints, 1, pose.position(),
                                                             planning::kDefaultWaypointSwitch_mm)
                                   : 1;
    in.target = path && path.waypoints.size() > 1 ? path.waypoints[target] : goal.pose.position();
    in.stop_at_target = !path || target + 1 >= path.waypoints.size();
    const dwa::CycleResult res = controller.cycle(in);
    EXPECT_EQ(panel.examined, static_cast<int>(controller.samples().size())) << panel.sampler;
    EXPECT_EQ(panel.admissible, res.stats.admissible);
    EXPECT_GT(panel.examined, 100);
    std::set<int> rays;
    for (const dwa::Sample& smp : controller.samples()) {
      if (smp.ray >= 0) rays.insert(smp.ray);
    }
    ASSERT_EQ(panel.has_chosen, res.chosen >= 0);
    // search space, window, current speeds; the axes and diagonals that cross the zoom; the
    // chosen sample, the rays and every sample
    const geometry::Box& z = panel.zoom_mm_s;
    const int lines = (z.min.x <= 0 && z.max.x >= 0) + (z.min.y <= 0 && z.max.y >= 0) +
                      (std::max(z.min.x, z.min.y) <= std::min(z.max.x, z.max.y)) +
                      (std::max(z.min.x, -z.max.y) <= std::min(z.max.x, -z.min.y));
    expected_paths +=
        3 + lines + (panel.has_chosen ? 1 : 0) + static_cast<int>(rays.size()) + panel.examined;
    if (panel.has_chosen) {
      const dwa::WheelSpeeds chosen =
          controller.samples()[static_cast<std::size_t>(res.chosen)].speeds;
      EXPECT_EQ(panel.chosen_left_mm_s, chosen.left_mm_s);
      EXPECT_EQ(panel.chosen_right_mm_s, chosen.right_mm_s);
    }
  }
  EXPECT_EQ(body_paths(svg), expected_paths);
  const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
  for (const render::SamplesPanelInfo& panel : info.panels) {
    if (!panel.has_chosen) continue;
    const Vec2 d = panel.to_device(panel.chosen_left_mm_s, panel.chosen_right_mm_s);
    EXPECT_TRUE(near(img.at(d + Vec2{0.5, -3.0}), kChosenColour, 20)) << panel.sampler;
  }
}

TEST_P(RenderMap, ViewsAreDeterministic) {
  const map::Bundle& b = bundle_of(GetParam());
  for (const render::ViewKind kind : {render::ViewKind::collision, render::ViewKind::samples}) {
    render::RenderOptions o;
    o.view_kind = kind;
    o.probe_pose = b.map.goals.front().pose;
    o.wheel_left_mm_s = 200;
    o.wheel_right_mm_s = 260;
    o.goal = b.map.goals.back().name;
    o.sampling = "stochastic-radial";
    for (const render::Format f : {render::Format::svg, render::Format::png}) {
      const std::string first = render::render_to_bytes(b, o, f);
      EXPECT_EQ(difference(render::render_to_bytes(b, o, f), first), "");
    }
  }
}

// ---- trajectories

std::string synthetic_log(int rows, bool opponent) {
  std::string csv =
      "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s,cmd_left_mm_s,cmd_right_mm_s,shape,"
      "est_x_mm,est_y_mm,est_theta_rad,status,leg,opp_x_mm,opp_y_mm,cycle_ms\n";
  for (int i = 0; i < rows; ++i) {
    const double v = 10.0 * i;
    char row[256];
    std::snprintf(row, sizeof row,
                  "%.3f,%.1f,%.1f,0.1,%.1f,%.1f,0,0,%s,%.1f,%.1f,0.1,ok,0,%s,%s,0.1\n", 0.02 * i,
                  400.0 + 8.0 * i, 500.0 + 2.0 * i, v, v, i > 30 ? "arm_open" : "default",
                  400.0 + 8.0 * i, 510.0 + 2.0 * i, opponent ? "2000.0" : "nan",
                  opponent ? std::to_string(1500 - 3 * i).c_str() : "nan");
    csv += row;
  }
  return csv;
}

TEST(RenderTrajectory, TrueDeadReckonedOutlinesAndOpponent) {
  const map::Bundle& b = bundle_of("eurobot");
  for (const bool opponent : {false, true}) {
    render::RenderOptions o = bare({"trajectory"});
    o.trajectory = trajectory::parse_csv(synthetic_log(50, opponent), "run.csv");
    o.every = 10;
    ASSERT_EQ(o.trajectory->rows.size(), 50u);
    EXPECT_EQ(o.trajectory->rows[40].shape, "arm_open");
    EXPECT_EQ(o.trajectory->rows[3].opponent.has_value(), opponent);
    // Runs of rows in one speed bin (floor(16 |v| / vmax)).
    int runs = 0, last = -1;
    for (int i = 1; i < 50; ++i) {
      const int bin = std::min(
          15, static_cast<int>(std::floor(16.0 * 10.0 * i / b.map.robot.max_wheel_speed_mm_s)));
      runs += bin != last ? 1 : 0;
      last = bin;
    }
    const int outlines = 5 + 1;  // rows 0, 10, ..., 40 and the last
    render::RenderInfo info;
    const std::string svg = render::render_to_bytes(b, o, render::Format::svg, &info);
    EXPECT_EQ(body_paths(svg), 1 + outlines + 1 + runs + (opponent ? 1 : 0));
    const Image img = decode_png(render::render_to_bytes(b, o, render::Format::png));
    const render::PictureGeometry g = render::picture_geometry(b, o);
    EXPECT_FALSE(near(img.at(g.to_device({400.0 + 8 * 25, 500.0 + 2 * 25})), kTableColour, 10));
    EXPECT_TRUE(near(img.at(g.to_device({1500, 1800})), kTableColour));
  }
}

TEST(RenderTrajectory, BadLogsAreClearErrors) {
  auto message = [](const std::string& text) -> std::string {
    try {
      trajectory::parse_csv(text, "run.csv");
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(""), "run.csv: error: empty trajectory log: expected a CSV header line");
  EXPECT_EQ(message("t_s,x_mm,y_mm\n1,2,3\n").substr(0, 54),
            "run.csv:1:1: error: the header has no column 'theta_ra");
  const std::string header = "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s\n";
  EXPECT_EQ(message(header), "run.csv:1: error: the trajectory log has a header but no rows");
  EXPECT_EQ(message(header + "0,1,2,3,4,5\n0,1,2,3,4\n"),
            "run.csv:3:1: error: expected 6 fields as in the header, got 5");
  EXPECT_EQ(message(header + "0,1,2x,3,4,5\n"),
            "run.csv:2:5: error: column 'y_mm': '2x' is not a finite number");
  EXPECT_EQ(message(header + "0,1,nan,3,4,5\n"),
            "run.csv:2:5: error: column 'y_mm': 'nan' is not a finite number");
  EXPECT_EQ(message(header + "0,1,2,3,4,5\r\n\n0.1,1,2,3,4,5\n"), "");
  // The fuzzer's find: a leg of 1e300 was cast to int (undefined behaviour).
  const std::string with_leg = "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s,leg\n";
  EXPECT_EQ(
      message(with_leg + "0,1,2,3,4,5,1e300\n"),
      "run.csv:2:13: error: column 'leg': '1e300' is not a leg index (a whole number from 0)");
  EXPECT_EQ(message(with_leg + "0,1,2,3,4,5,-1\n").substr(0, 38),
            "run.csv:2:13: error: column 'leg': '-1");
  EXPECT_EQ(message(with_leg + "0,1,2,3,4,5,1.5\n").substr(0, 39),
            "run.csv:2:13: error: column 'leg': '1.5");
  EXPECT_EQ(trajectory::parse_csv(with_leg + "0,1,2,3,4,5,3\n", "r.csv").rows[0].leg, 3);
  // Columns by name, in any order, extra ones ignored.
  const render::Trajectory t = trajectory::parse_csv(
      "extra,v_right_mm_s,v_left_mm_s,theta_rad,y_mm,x_mm,t_s\nz,1,2,3,4,5,6\n", "r.csv");
  EXPECT_EQ(t.rows[0].pose.x_mm, 5);
  EXPECT_EQ(t.rows[0].v_left_mm_s, 2);
  EXPECT_FALSE(t.rows[0].est.has_value());
}

TEST_F(RenderFiles, CliRendersEveryView) {
  const fs::path bundle = root_ / "bundle";
  map::write_bundle(bundle_of("eurobot"), bundle.string());
  const fs::path log = root_ / "run.csv";
  { std::ofstream(log) << synthetic_log(40, true); }
  std::string err;
  EXPECT_EQ(run({bundle.string(), "-o", (root_ / "a.png").string(), "--layers",
                 "nf,obstacles,graph,path,goals", "--goal", "target", "--from", "start", "--to",
                 "2600,500"},
                nullptr, &err),
            0)
      << err;
  EXPECT_EQ(run({bundle.string(), "-o", (root_ / "t.svg").string(), "--trajectory", log.string()},
                nullptr, &err),
            0)
      << err;
  EXPECT_EQ(run({bundle.string(), "-o", (root_ / "c.png").string(), "--view-kind", "collision",
                 "--pose", "700,1000,0", "--wheels", "300,340"},
                nullptr, &err),
            0)
      << err;
  EXPECT_EQ(
      run({bundle.string(), "-o", (root_ / "s.png").string(), "--view-kind", "samples", "--pose",
           "850,1000,5", "--wheels", "380,380", "--goal", "target", "--sampling", "radial"},
          nullptr, &err),
      0)
      << err;
  { std::ofstream(log) << "t_s,x_mm\n"; }
  EXPECT_EQ(run({bundle.string(), "-o", (root_ / "bad.png").string(), "--trajectory", log.string()},
                nullptr, &err),
            2);
  EXPECT_EQ(err, log.string() +
                     ":1:1: error: the header has no column 'y_mm' (a nav-run --log "
                     "file starts with t_s,x_mm,y_mm,theta_rad,v_left_mm_s,"
                     "v_right_mm_s,...)\n");
  EXPECT_FALSE(fs::exists(root_ / "bad.png"));
}

}  // namespace
