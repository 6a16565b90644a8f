// read_bundle: the artefact directory nav-run, nav-render and nav-sim load (manifest JSON, map
// and geometry JSON, tangent graphs, .npy grids). Input: the directory's files, each introduced
// by a line "=== NAME". Unless the input starts with '!', the harness then writes the true size
// and SHA-256 of every file into the manifest's file list, so that mutations get past the
// integrity check into the decoders (a fuzzer cannot forge SHA-256).
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "nav/map/bundle.hpp"
#include "nav/map/digest.hpp"

namespace fs = std::filesystem;

namespace {

bool plain_name(std::string_view name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::map<std::string, std::string> split_files(std::string_view text) {
  std::map<std::string, std::string> files;
  std::string* current = nullptr;
  std::size_t from = 0;
  while (from < text.size()) {
    std::size_t to = text.find('\n', from);
    const bool last = to == std::string_view::npos;
    if (last) to = text.size();
    const std::string_view line = text.substr(from, to - from);
    if (line.starts_with("=== ")) {
      const std::string name(line.substr(4));
      current = plain_name(name) ? &files[name] : nullptr;
      if (current != nullptr) current->clear();
    } else if (current != nullptr) {
      current->append(line);
      if (!last) current->push_back('\n');
    }
    from = to + 1;
  }
  return files;
}

void fix_up_manifest(std::map<std::string, std::string>& files) {
  const auto it = files.find("manifest.json");
  if (it == files.end()) return;
  nlohmann::json manifest = nlohmann::json::parse(it->second, nullptr, false);
  if (!manifest.is_object() || !manifest.contains("files") || !manifest["files"].is_array()) return;
  for (nlohmann::json& f : manifest["files"]) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string()) continue;
    const auto file = files.find(f["path"].get<std::string>());
    if (file == files.end()) continue;
    f["bytes"] = file->second.size();
    f["sha256"] = nav::map::sha256_hex(file->second);
  }
  it->second = manifest.dump(1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::map<std::string, std::string> files = split_files(text);
  if (!text.starts_with("!")) fix_up_manifest(files);
  const fs::path dir = nav::fuzz::scratch_dir() / "bundle";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directory(dir);
  for (const auto& [name, bytes] : files) nav::fuzz::write_file(dir / name, bytes);
  nav::fuzz::expect_only_nav_errors([&] {
    const nav::map::Bundle b = nav::map::read_bundle(dir.string());
    // What the runtime relies on after a successful read: indices in range, full grids.
    for (const auto& g : b.graphs) {
      const nav::map::ShapeGeometry* shape = b.find_shape(g.shape);
      if (shape == nullptr) std::abort();
      for (const auto& n : g.nodes) {
        if (n[0] < 0 || static_cast<std::size_t>(n[0]) >= shape->pieces.size()) std::abort();
      }
      for (const auto& e : g.edges) {
        if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(e[0]) >= g.nodes.size() ||
            static_cast<std::size_t>(e[1]) >= g.nodes.size())
          std::abort();
      }
    }
    for (const auto& s : b.shapes) {
      for (const auto& p : s.pieces) {
        if (p.obstacle < 0 || static_cast<std::size_t>(p.obstacle) >= b.obstacles.size())
          std::abort();
      }
    }
    for (const auto& g : b.nav_grids) {
      if (g.values.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height))
        std::abort();
    }
  });
  return 0;
}
