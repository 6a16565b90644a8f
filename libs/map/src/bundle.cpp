#include "nav/map/bundle.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "nav/core/error.hpp"
#include "nav/map/digest.hpp"

namespace nav::map {

namespace fs = std::filesystem;
using geometry::ExpandedElement;
using geometry::ExpandedPiece;
using geometry::Polygon;
using geometry::Vec2;
using nlohmann::json;

const ShapeGeometry* Bundle::find_shape(const std::string& name) const {
  for (const ShapeGeometry& s : shapes) {
    if (s.shape == name) return &s;
  }
  return nullptr;
}

const NavGrid* Bundle::find_nav_grid(const std::string& goal, const std::string& shape) const {
  for (const NavGrid& g : nav_grids) {
    if (g.goal == goal && g.shape == shape) return &g;
  }
  return nullptr;
}

namespace {

constexpr const char* kManifest = "manifest.json";
constexpr const char* kMapFile = "map.json";
constexpr const char* kGeometryFile = "geometry.json";
constexpr const char* kRebuild = "; rebuild it with nav-map build";

// ---- JSON encoding. Doubles are written in shortest round-trip form, so reading gives back
// the same bits.

json vec(Vec2 v) { return json::array({v.x, v.y}); }
json poly(const Polygon& p) {
  json out = json::array();
  for (Vec2 v : p) out.push_back(vec(v));
  return out;
}
Vec2 to_vec(const json& j) {
  if (!j.is_array() || j.size() != 2) throw json::type_error::create(302, "expected [x, y]", &j);
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}
Polygon to_poly(const json& j) {
  Polygon p;
  for (const json& v : j) p.push_back(to_vec(v));
  return p;
}

json encode_map(const Map& m) {
  json shapes = json::array();
  for (const RobotShape& s : m.robot.shapes) {
    shapes.push_back({{"name", s.name}, {"polygon", poly(s.polygon)}});
  }
  json obstacles = json::array();
  for (const Obstacle& o : m.obstacles) {
    json j = {{"name", o.name}, {"polygon", poly(o.polygon)}, {"line", o.where.line}};
    if (o.circle) {
      j["circle"] = {{"center", vec(o.circle->center)},
                     {"radius_mm", o.circle->radius_mm},
                     {"sides", o.circle->sides}};
    }
    obstacles.push_back(std::move(j));
  }
  json goals = json::array();
  for (const Goal& g : m.goals) {
    goals.push_back({{"name", g.name}, {"pose", {g.pose.x_mm, g.pose.y_mm, g.pose.theta_rad}}});
  }
  json out = {{"name", m.name},
              {"table", {{"width_mm", m.table.width_mm}, {"height_mm", m.table.height_mm}}},
              {"robot",
               {{"wheel_base_mm", m.robot.wheel_base_mm},
                {"max_wheel_speed_mm_s", m.robot.max_wheel_speed_mm_s},
                {"max_wheel_accel_mm_s2", m.robot.max_wheel_accel_mm_s2},
                {"cycle_s", m.robot.cycle_s},
                {"shapes", shapes}}},
              {"obstacles", obstacles},
              {"goals", goals}};
  // Only when the map declares one, so a map without it gives the same bytes as before.
  if (m.symmetry) {
    out["symmetry"] = {{"axis", to_string(m.symmetry->axis)},
                       {"at_mm", m.symmetry->at_mm},
                       {"one_sided", m.symmetry->one_sided}};
  }
  return out;
}

// Optional: bundles built before symmetry existed have no "symmetry" and load as before.
std::optional<Symmetry> decode_symmetry(const json& j, const Map& m) {
  if (!j.contains("symmetry")) return std::nullopt;
  const json& s = j.at("symmetry");
  Symmetry out;
  const std::string axis = s.at("axis").get<std::string>();
  if (axis != "x" && axis != "y") {
    throw json::other_error::create(501, "symmetry axis must be x or y", &s);
  }
  out.axis = axis == "x" ? SymmetryAxis::x : SymmetryAxis::y;
  out.at_mm = s.at("at_mm").get<double>();
  const double extent = out.axis == SymmetryAxis::x ? m.table.width_mm : m.table.height_mm;
  if (!(out.at_mm > 0.0 && out.at_mm < extent)) {
    throw json::out_of_range::create(401, "symmetry at_mm is not inside the table", &s);
  }
  for (const json& name : s.at("one_sided")) {
    out.one_sided.push_back(name.get<std::string>());
    const bool known = std::any_of(m.obstacles.begin(), m.obstacles.end(), [&](const Obstacle& o) {
      return o.name == out.one_sided.back();
    });
    if (!known) {
      throw json::out_of_range::create(401, "symmetry one_sided names a missing obstacle", &name);
    }
  }
  return out;
}

Map decode_map(const json& j, const std::string& source_file) {
  Map m;
  m.name = j.at("name").get<std::string>();
  m.table.width_mm = j.at("table").at("width_mm").get<double>();
  m.table.height_mm = j.at("table").at("height_mm").get<double>();
  const json& r = j.at("robot");
  m.robot.wheel_base_mm = r.at("wheel_base_mm").get<double>();
  m.robot.max_wheel_speed_mm_s = r.at("max_wheel_speed_mm_s").get<double>();
  m.robot.max_wheel_accel_mm_s2 = r.at("max_wheel_accel_mm_s2").get<double>();
  m.robot.cycle_s = r.at("cycle_s").get<double>();
  for (const json& s : r.at("shapes")) {
    m.robot.shapes.push_back({s.at("name").get<std::string>(), to_poly(s.at("polygon"))});
  }
  for (const json& o : j.at("obstacles")) {
    Obstacle ob;
    ob.name = o.at("name").get<std::string>();
    ob.polygon = to_poly(o.at("polygon"));
    ob.where = {source_file, o.at("line").get<int>(), 0};
    if (o.contains("circle")) {
      const json& c = o.at("circle");
      ob.circle =
          Circle{to_vec(c.at("center")), c.at("radius_mm").get<double>(), c.at("sides").get<int>()};
    }
    m.obstacles.push_back(std::move(ob));
  }
  for (const json& g : j.at("goals")) {
    const json& p = g.at("pose");
    m.goals.push_back({g.at("name").get<std::string>(),
                       {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()}});
  }
  m.symmetry = decode_symmetry(j, m);
  return m;
}

json encode_element(const ExpandedElement& e) {
  json j = {{"kind", e.kind == ExpandedElement::Kind::arc ? "arc" : "segment"},
            {"a", vec(e.a)},
            {"b", vec(e.b)},
            {"normal", vec(e.normal)},
            {"radius_mm", e.radius_mm},
            {"source", e.source}};
  if (e.kind == ExpandedElement::Kind::arc) {
    j["center"] = vec(e.center);
    j["start_angle_rad"] = e.start_angle_rad;
    j["sweep_rad"] = e.sweep_rad;
  }
  return j;
}

ExpandedElement decode_element(const json& j) {
  ExpandedElement e;
  const std::string kind = j.at("kind").get<std::string>();
  if (kind != "arc" && kind != "segment") {
    throw json::other_error::create(501, "element kind must be arc or segment", &j);
  }
  e.kind = kind == "arc" ? ExpandedElement::Kind::arc : ExpandedElement::Kind::segment;
  e.a = to_vec(j.at("a"));
  e.b = to_vec(j.at("b"));
  e.normal = to_vec(j.at("normal"));
  e.radius_mm = j.at("radius_mm").get<double>();
  e.source = j.at("source").get<int>();
  if (e.kind == ExpandedElement::Kind::arc) {
    e.center = to_vec(j.at("center"));
    e.start_angle_rad = j.at("start_angle_rad").get<double>();
    e.sweep_rad = j.at("sweep_rad").get<double>();
  }
  return e;
}

json encode_geometry(const Bundle& b) {
  json obstacles = json::array();
  for (const ObstacleGeometry& o : b.obstacles) {
    json pieces = json::array();
    for (const Polygon& p : o.pieces) pieces.push_back(poly(p));
    obstacles.push_back(
        {{"name", o.name}, {"border", o.border}, {"polygon", poly(o.polygon)}, {"pieces", pieces}});
  }
  json shapes = json::array();
  for (const ShapeGeometry& s : b.shapes) {
    json pieces = json::array();
    for (const ExpandedPieceRef& p : s.pieces) {
      const ExpandedPiece& e = p.expanded;
      json elements = json::array();
      for (const ExpandedElement& el : e.elements) elements.push_back(encode_element(el));
      pieces.push_back({{"obstacle", p.obstacle},
                        {"piece", p.piece},
                        {"source", poly(e.piece)},
                        {"radius_mm", e.radius_mm},
                        {"elements", elements},
                        {"circumscribed", poly(e.circumscribed)},
                        {"box", {e.box.min.x, e.box.min.y, e.box.max.x, e.box.max.y}}});
    }
    shapes.push_back({{"shape", s.shape}, {"radius_mm", s.radius_mm}, {"pieces", pieces}});
  }
  return {{"obstacles", obstacles}, {"shapes", shapes}};
}

void decode_geometry(const json& j, Bundle& b) {
  for (const json& o : j.at("obstacles")) {
    ObstacleGeometry g;
    g.name = o.at("name").get<std::string>();
    g.border = o.at("border").get<bool>();
    g.polygon = to_poly(o.at("polygon"));
    for (const json& p : o.at("pieces")) g.pieces.push_back(to_poly(p));
    b.obstacles.push_back(std::move(g));
  }
  for (const json& s : j.at("shapes")) {
    ShapeGeometry g;
    g.shape = s.at("shape").get<std::string>();
    g.radius_mm = s.at("radius_mm").get<double>();
    for (const json& p : s.at("pieces")) {
      ExpandedPieceRef ref;
      ref.obstacle = p.at("obstacle").get<int>();
      ref.piece = p.at("piece").get<int>();
      if (ref.obstacle < 0 || ref.obstacle >= static_cast<int>(b.obstacles.size()) ||
          ref.piece < 0 ||
          ref.piece >=
              static_cast<int>(b.obstacles[static_cast<std::size_t>(ref.obstacle)].pieces.size())) {
        throw json::out_of_range::create(401, "expanded piece refers to a missing obstacle piece",
                                         &p);
      }
      ExpandedPiece& e = ref.expanded;
      e.piece = to_poly(p.at("source"));
      e.radius_mm = p.at("radius_mm").get<double>();
      for (const json& el : p.at("elements")) e.elements.push_back(decode_element(el));
      e.circumscribed = to_poly(p.at("circumscribed"));
      const json& box = p.at("box");
      e.box.min = {box.at(0).get<double>(), box.at(1).get<double>()};
      e.box.max = {box.at(2).get<double>(), box.at(3).get<double>()};
      g.pieces.push_back(std::move(ref));
    }
    b.shapes.push_back(std::move(g));
  }
}

// ---- planning artefacts: graph-<shape>.json and nf-<goal>-<shape>.npy

// Goal and shape names in file names: anything but letters, digits, '-' and '_' becomes '_'.
std::string file_token(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    if (!ok) c = '_';
  }
  return out;
}
std::string graph_file(const GraphData& g) { return "graph-" + file_token(g.shape) + ".json"; }
std::string grid_file(const NavGrid& g) {
  return "nf-" + file_token(g.goal) + "-" + file_token(g.shape) + ".npy";
}

json encode_graph(const GraphData& g) {
  json nodes = json::array(), edges = json::array();
  for (const auto& n : g.nodes) nodes.push_back({n[0], n[1]});
  for (const auto& e : g.edges) edges.push_back({e[0], e[1]});
  return {{"shape", g.shape}, {"nodes", nodes}, {"edges", edges}};
}

GraphData decode_graph(const json& j, const Bundle& b) {
  GraphData g;
  g.shape = j.at("shape").get<std::string>();
  const ShapeGeometry* shape = b.find_shape(g.shape);
  if (shape == nullptr) {
    throw json::other_error::create(501, "tangent graph of an unknown shape", &j);
  }
  for (const json& n : j.at("nodes")) {
    const std::array<int, 2> node = {n.at(0).get<int>(), n.at(1).get<int>()};
    if (n.size() != 2 || node[0] < 0 || node[0] >= static_cast<int>(shape->pieces.size()) ||
        node[1] < 0 ||
        node[1] >=
            static_cast<int>(
                shape->pieces[static_cast<std::size_t>(node[0])].expanded.circumscribed.size())) {
      throw json::out_of_range::create(401, "graph node is not a vertex of an expanded piece", &n);
    }
    g.nodes.push_back(node);
  }
  for (const json& e : j.at("edges")) {
    const std::array<int, 2> edge = {e.at(0).get<int>(), e.at(1).get<int>()};
    const int n = static_cast<int>(g.nodes.size());
    if (e.size() != 2 || edge[0] < 0 || edge[1] < 0 || edge[0] >= n || edge[1] >= n) {
      throw json::out_of_range::create(401, "graph edge refers to a missing node", &e);
    }
    g.edges.push_back(edge);
  }
  return g;
}

json grid_meta(const NavGrid& g) {
  return {{"path", grid_file(g)},
          {"goal", g.goal},
          {"shape", g.shape},
          {"dtype", "<f4"},
          {"origin_mm", vec(g.origin_mm)},
          {"resolution_mm", g.resolution_mm},
          {"size", {g.width, g.height}},
          {"clearance_mm", g.clearance_mm},
          {"corridor_mm", g.corridor_mm}};
}

NavGrid decode_grid_meta(const json& j) {
  NavGrid g;
  g.goal = j.at("goal").get<std::string>();
  g.shape = j.at("shape").get<std::string>();
  g.origin_mm = to_vec(j.at("origin_mm"));
  g.resolution_mm = j.at("resolution_mm").get<double>();
  g.width = j.at("size").at(0).get<int>();
  g.height = j.at("size").at(1).get<int>();
  g.clearance_mm = j.at("clearance_mm").get<double>();
  g.corridor_mm = j.at("corridor_mm").get<double>();
  if (!(g.resolution_mm > 0.0) || g.width <= 0 || g.height <= 0) {
    throw json::out_of_range::create(401, "NF grid with a non-positive size or resolution", &j);
  }
  return g;
}

// ---- files

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(SourceLocation{path.string(), 0, 0},
                std::string("cannot open: ") + std::strerror(errno));
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Written and flushed to the disk before the bundle is swapped in, so a power cut after the
// swap cannot leave a renamed directory of empty files.
void write_file_synced(const fs::path& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error(SourceLocation{path.string(), 0, 0},
                std::string("cannot create: ") + std::strerror(errno));
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      throw Error(SourceLocation{path.string(), 0, 0},
                  std::string("cannot write: ") + std::strerror(saved));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw Error(SourceLocation{path.string(), 0, 0},
                std::string("cannot flush: ") + std::strerror(errno));
  }
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

[[noreturn]] void bundle_error(const fs::path& file, const std::string& message) {
  throw Error(SourceLocation{file.string(), 0, 0}, message);
}

json parse_json(const fs::path& file, const std::string& bytes) {
  try {
    return json::parse(bytes);
  } catch (const json::parse_error& e) {
    bundle_error(file, "not valid JSON at byte " + std::to_string(e.byte) +
                           ": the file is truncated or altered" + kRebuild);
  } catch (const json::exception& e) {
    // The parser throws out_of_range (not parse_error) for a number too large for a double.
    bundle_error(file, std::string("not valid JSON (") + e.what() +
                           "): the file is truncated or altered" + kRebuild);
  }
}

}  // namespace

void write_bundle(const Bundle& bundle, const std::string& dir, const BundleWriteOptions& options) {
  const fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  const fs::path clean = target.has_filename() ? target : target.parent_path();
  const fs::path parent = clean.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (fs::exists(clean) &&
      (!fs::is_directory(clean) || (!fs::is_empty(clean) && !fs::exists(clean / kManifest)))) {
    bundle_error(clean, "refusing to replace it: it exists and is not a tablenav bundle (no " +
                            std::string(kManifest) + ")");
  }
  static int counter = 0;
  const fs::path tmp = parent / ("." + clean.filename().string() + ".tmp-" +
                                 std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec)) {
    bundle_error(tmp, "cannot create the temporary directory: " + ec.message());
  }
  try {
    std::vector<std::pair<std::string, std::string>> files = {
        {kMapFile, encode_map(bundle.map).dump(1) + "\n"},
        {kGeometryFile, encode_geometry(bundle).dump() + "\n"},
    };
    json graphs = json::array(), grids = json::array();
    for (const GraphData& g : bundle.graphs) {
      files.emplace_back(graph_file(g), encode_graph(g).dump() + "\n");
      graphs.push_back({{"path", graph_file(g)},
                        {"shape", g.shape},
                        {"nodes", g.nodes.size()},
                        {"edges", g.edges.size()}});
    }
    for (const NavGrid& g : bundle.nav_grids) {
      files.emplace_back(grid_file(g), encode_npy(g));
      grids.push_back(grid_meta(g));
    }
    json listed = json::array();
    for (const auto& [name, bytes] : files) {
      write_file_synced(tmp / name, bytes);
      if (options.after_file != nullptr) options.after_file(name);
      listed.push_back({{"path", name}, {"bytes", bytes.size()}, {"sha256", sha256_hex(bytes)}});
    }
    json shapes = json::array();
    for (const ShapeGeometry& s : bundle.shapes) {
      shapes.push_back({{"name", s.shape}, {"radius_mm", s.radius_mm}});
    }
    json goals = json::array();
    for (const Goal& g : bundle.map.goals) goals.push_back(g.name);
    json manifest = {
        {"format", kBundleFormat},
        {"tool", "tablenav " + bundle.tool_version},
        {"map", bundle.map.name},
        {"source_map", {{"path", bundle.source_map_path}, {"sha256", bundle.source_map_sha256}}},
        {"parameters",
         {{"decomposition", bundle.parameters.decomposition},
          {"max_overshoot_mm", bundle.parameters.max_overshoot_mm},
          {"border_thickness_mm", bundle.parameters.border_thickness_mm}}},
        {"shapes", shapes},
        {"goals", goals},
        {"files", listed}};
    if (!graphs.empty()) manifest["graphs"] = graphs;
    if (!grids.empty()) manifest["nav_grids"] = grids;
    write_file_synced(tmp / kManifest, manifest.dump(2) + "\n");
    if (options.after_file != nullptr) options.after_file(kManifest);
    sync_directory(tmp);

    if (fs::exists(clean)) {
      // Atomic swap where the file system allows it; otherwise move the old bundle aside first,
      // so at every instant one complete bundle exists under a known name.
      if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, clean.c_str(), RENAME_EXCHANGE) != 0) {
        const fs::path old = tmp.string() + ".old";
        fs::rename(clean, old);
        fs::rename(tmp, clean);
        fs::remove_all(old, ec);
      } else {
        fs::remove_all(tmp, ec);  // now holds the previous bundle
      }
    } else {
      fs::rename(tmp, clean);
    }
    sync_directory(parent);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

Bundle read_bundle(const std::string& dir, const BundleReadOptions& options) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) {
    bundle_error(root, "not a bundle directory (build one with nav-map build MAP -o DIR)");
  }
  const fs::path manifest_path = root / kManifest;
  if (!fs::exists(manifest_path)) {
    bundle_error(manifest_path, "missing: this is not a bundle built by nav-map build");
  }
  const json manifest = parse_json(manifest_path, read_file(manifest_path));
  Bundle b;
  try {
    const std::string format = manifest.at("format").get<std::string>();
    if (format != kBundleFormat) {
      bundle_error(manifest_path, "bundle format '" + format +
                                      "' is not supported: this tool reads '" + kBundleFormat +
                                      "'" + kRebuild);
    }
    b.format = format;
    std::string tool = manifest.at("tool").get<std::string>();
    b.tool_version = tool.rfind("tablenav ", 0) == 0 ? tool.substr(9) : tool;
    b.source_map_path = manifest.at("source_map").at("path").get<std::string>();
    b.source_map_sha256 = manifest.at("source_map").at("sha256").get<std::string>();
    const json& p = manifest.at("parameters");
    b.parameters.decomposition = p.at("decomposition").get<std::string>();
    b.parameters.max_overshoot_mm = p.at("max_overshoot_mm").get<double>();
    b.parameters.border_thickness_mm = p.at("border_thickness_mm").get<double>();
  } catch (const json::exception& e) {
    bundle_error(manifest_path, std::string("malformed manifest (") + e.what() + ")" + kRebuild);
  }

  // Every listed file must be there with its size and digest before any of it is trusted.
  std::string map_bytes, geometry_bytes;
  std::map<std::string, std::string> other_bytes;  // planning artefacts, verified
  try {
    for (const json& f : manifest.at("files")) {
      const std::string name = f.at("path").get<std::string>();
      if (name.find('/') != std::string::npos || name.starts_with(".")) {
        bundle_error(manifest_path, "lists a file outside the bundle: '" + name + "'");
      }
      const fs::path path = root / name;
      if (!fs::exists(path)) {
        bundle_error(path, "missing (the manifest lists it)" + std::string(kRebuild));
      }
      std::string bytes = read_file(path);
      const std::size_t expected = f.at("bytes").get<std::size_t>();
      if (bytes.size() != expected) {
        bundle_error(path, std::to_string(bytes.size()) + " bytes where the manifest says " +
                               std::to_string(expected) + ": the file is truncated or altered" +
                               kRebuild);
      }
      if (sha256_hex(bytes) != f.at("sha256").get<std::string>()) {
        bundle_error(path, "SHA-256 differs from the manifest: the file was altered" +
                               std::string(kRebuild));
      }
      if (name == kMapFile) map_bytes = std::move(bytes);
      if (name == kGeometryFile) geometry_bytes = std::move(bytes);
      if (name != kMapFile && name != kGeometryFile) other_bytes[name] = std::move(bytes);
    }
  } catch (const json::exception& e) {
    bundle_error(manifest_path, std::string("malformed file list (") + e.what() + ")" + kRebuild);
  }
  for (const char* required : {kMapFile, kGeometryFile}) {
    if ((required == kMapFile ? map_bytes : geometry_bytes).empty()) {
      bundle_error(manifest_path, std::string("does not list ") + required + kRebuild);
    }
  }

  if (options.check_source_map && !b.source_map_path.empty() && fs::exists(b.source_map_path)) {
    const std::string now = sha256_hex(read_file(b.source_map_path));
    if (now != b.source_map_sha256) {
      bundle_error(root, "the map " + b.source_map_path +
                             " changed since this bundle was built from it (SHA-256 " +
                             now.substr(0, 12) + "… vs " + b.source_map_sha256.substr(0, 12) +
                             "…)" + kRebuild);
    }
  }

  const fs::path map_path = root / kMapFile;
  const fs::path geometry_path = root / kGeometryFile;
  try {
    b.map = decode_map(parse_json(map_path, map_bytes), b.source_map_path);
  } catch (const json::exception& e) {
    bundle_error(map_path, std::string("malformed (") + e.what() + ")" + kRebuild);
  }
  try {
    decode_geometry(parse_json(geometry_path, geometry_bytes), b);
  } catch (const json::exception& e) {
    bundle_error(geometry_path, std::string("malformed (") + e.what() + ")" + kRebuild);
  }
  if (b.shapes.size() != b.map.robot.shapes.size()) {
    bundle_error(geometry_path, "has " + std::to_string(b.shapes.size()) + " shape sets for " +
                                    std::to_string(b.map.robot.shapes.size()) + " robot shapes" +
                                    kRebuild);
  }

  // Planning artefacts named in the manifest must be among the verified files.
  const auto artefact = [&](const std::string& name) -> const std::string& {
    const auto it = other_bytes.find(name);
    if (it == other_bytes.end()) {
      bundle_error(manifest_path, "names '" + name + "' but does not list it in files" + kRebuild);
    }
    return it->second;
  };
  std::vector<std::pair<std::string, NavGrid>> grids;
  try {
    if (manifest.contains("nav_grids")) {
      for (const json& g : manifest.at("nav_grids")) {
        grids.emplace_back(g.at("path").get<std::string>(), decode_grid_meta(g));
      }
    }
  } catch (const json::exception& e) {
    bundle_error(manifest_path, std::string("malformed nav_grids (") + e.what() + ")" + kRebuild);
  }
  if (manifest.contains("graphs")) {
    std::vector<std::string> graph_files;
    try {
      for (const json& g : manifest.at("graphs"))
        graph_files.push_back(g.at("path").get<std::string>());
    } catch (const json::exception& e) {
      bundle_error(manifest_path, std::string("malformed graphs (") + e.what() + ")" + kRebuild);
    }
    for (const std::string& name : graph_files) {
      const fs::path path = root / name;
      try {
        b.graphs.push_back(decode_graph(parse_json(path, artefact(name)), b));
      } catch (const json::exception& e) {
        bundle_error(path, std::string("malformed (") + e.what() + ")" + kRebuild);
      }
    }
  }
  for (auto& [name, grid] : grids) {
    const std::string why = decode_npy(artefact(name), grid);
    if (!why.empty()) bundle_error(root / name, why + kRebuild);
    b.nav_grids.push_back(std::move(grid));
  }
  return b;
}

}  // namespace nav::map
