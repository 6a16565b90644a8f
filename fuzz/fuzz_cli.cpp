// The command lines of nav-map, nav-run, nav-render and nav-sim, run through their main
// functions. Input: 1 byte choosing the tool, then its arguments one per line.
//
// The tools run in a scratch directory that holds small fixtures (map.yaml, bad.yaml, a bundle
// b built from map.yaml, params.yaml, mission.yaml, opponent.yaml, drives.yaml, cia402.yaml,
// can.log, traj.csv). Arguments with '/' or ".." are skipped so nothing outside it is read or
// written, and so are UDP and SocketCAN buses (no packets to the network, no ports taken from
// other programs); the interrupt flag is set from the start, so nav-run and nav-sim check every
// input, open the bus and stop at their first cycle. After each run: the exit code is 0, 1 or 2,
// no temporary (half-written) file is left, and the fixtures are put back.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "nav/cli/nav_map.hpp"
#include "nav/cli/nav_render.hpp"
#include "nav/cli/nav_run.hpp"
#include "nav/cli/nav_sim.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path work;  // the scratch directory the tools run in

// Runs the tools inside the scratch directory, and gives libFuzzer its own working directory
// back (it reads corpus files by relative path).
class Cwd {
 public:
  Cwd() : home_(::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (home_ < 0 || ::chdir(work.c_str()) != 0) std::abort();
  }
  ~Cwd() {
    if (::fchdir(home_) != 0) std::abort();
    ::close(home_);
  }
  Cwd(const Cwd&) = delete;
  Cwd& operator=(const Cwd&) = delete;

 private:
  int home_;
};

struct Snapshot {
  std::string bytes;
  struct stat st {};
};

std::map<fs::path, Snapshot> fixtures;  // relative path -> pristine content

bool same_stat(const struct stat& a, const struct stat& b) {
  return a.st_ino == b.st_ino && a.st_size == b.st_size && a.st_mtim.tv_sec == b.st_mtim.tv_sec &&
         a.st_mtim.tv_nsec == b.st_mtim.tv_nsec && S_ISREG(b.st_mode);
}

void record(const fs::path& rel) {
  Snapshot& s = fixtures[rel];
  if (::lstat((work / rel).c_str(), &s.st) != 0) std::abort();
}

void set_up() {
  work = nav::fuzz::scratch_dir() / "cli";
  fs::create_directories(work);
  const fs::path src = FUZZ_SOURCE_DIR;
  const std::pair<const char*, fs::path> files[] = {
      {"map.yaml", src / "fuzz/corpus/tiny-map.yaml"},
      {"bad.yaml", src / "tests/fixtures/bad/self-intersecting.yaml"},
      {"params.yaml", src / "tests/scenarios/params/noisy.yaml"},
      {"mission.yaml", src / "fuzz/corpus/run_inputs/mission-tiny"},
      {"opponent.yaml", src / "tests/scenarios/opponent-crossing.yaml"},
      {"drives.yaml", src / "config/drives-odrive.yaml"},
      {"cia402.yaml", src / "config/drives-cia402.yaml"},
      {"can.log", src / "fuzz/corpus/candump/odrive-heartbeats.log"},
      {"traj.csv", src / "fuzz/corpus/trajectory_csv/tiny-run.csv"},
  };
  for (const auto& [name, from] : files) {
    std::string bytes = slurp(from);
    if (name == std::string("mission.yaml")) bytes = bytes.substr(1);  // corpus selector byte
    nav::fuzz::write_file(work / name, bytes);
  }
  const Cwd in_work;
  std::ostringstream out, err;
  const char* build[] = {"nav-map", "build", "map.yaml", "-o", "b", "--resolution-mm", "100"};
  if (nav::cli::nav_map_main(7, build, out, err) != 0) {
    std::fprintf(stderr, "fuzz_cli: cannot build the fixture bundle: %s\n", err.str().c_str());
    std::abort();
  }
  for (const auto& entry : fs::recursive_directory_iterator(work)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), work);
    fixtures[rel].bytes = slurp(entry.path());
    record(rel);
  }
}

// Removes what the run created, puts back what it changed; aborts on a left temporary file.
void check_and_restore() {
  std::vector<fs::path> extra;
  for (auto it = fs::recursive_directory_iterator(work); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::path rel = fs::relative(it->path(), work);
    const std::string name = rel.filename().string();
    if (name.find(".tmp-") != std::string::npos) {
      std::fprintf(stderr, "fuzz_cli: a run left the temporary file %s\n", rel.c_str());
      std::abort();
    }
    if (it->is_directory() && !it->is_symlink()) {
      if (rel != "b") {  // the fixture bundle's directory; anything else was made by the run
        extra.push_back(rel);
        it.disable_recursion_pending();
      }
      continue;
    }
    const auto f = fixtures.find(rel);
    if (f == fixtures.end()) {
      extra.push_back(rel);
      continue;
    }
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !same_stat(f->second.st, st)) {
      fs::remove_all(it->path());
      nav::fuzz::write_file(it->path(), f->second.bytes);
      record(rel);
    }
  }
  for (const fs::path& rel : extra) fs::remove_all(work / rel);
  for (const auto& [rel, snap] : fixtures) {
    if (!fs::exists(fs::symlink_status(work / rel))) {
      fs::create_directories((work / rel).parent_path());
      nav::fuzz::write_file(work / rel, snap.bytes);
      record(rel);
    }
  }
}

bool safe_argument(const std::string& a) {
  if (a.find('/') != std::string::npos || a.find("..") != std::string::npos) return false;
  std::string lower(a);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  // Nor the service (it listens until a signal) or a paced simulation (it sleeps).
  return lower.find("udp") == std::string::npos && lower.find("socketcan") == std::string::npos &&
         lower.find("serve") == std::string::npos && lower.find("speed") == std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = (set_up(), true);
  (void)ready;
  if (size < 1 || size > 2048) return 0;
  static const char* const kTools[] = {"nav-map", "nav-run", "nav-render", "nav-sim"};
  const int tool = data[0] % 4;
  std::vector<std::string> args = {kTools[tool]};
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::size_t from = 0;
  while (from < text.size() && args.size() < 32) {
    std::size_t to = text.find('\n', from);
    if (to == std::string::npos) to = text.size();
    args.push_back(text.substr(from, to - from));
    from = to + 1;
  }
  for (const std::string& a : args) {
    if (!safe_argument(a) || a.find('\0') != std::string::npos) return 0;
  }
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  const int argc = static_cast<int>(args.size());

  static volatile std::sig_atomic_t interrupt = 1;
  const Cwd in_work;
  std::ostringstream out, err;
  int rc = 0;
  switch (tool) {
    case 0:
      rc = nav::cli::nav_map_main(argc, argv.data(), out, err);
      break;
    case 1:
      rc = nav::cli::nav_run_main(argc, argv.data(), out, err, &interrupt);
      break;
    case 2:
      rc = nav::cli::nav_render_main(argc, argv.data(), out, err);
      break;
    default:
      rc = nav::cli::nav_sim_main(argc, argv.data(), out, err, &interrupt);
      break;
  }
  static const bool verbose = std::getenv("FUZZ_CLI_VERBOSE") != nullptr;  // corpus debugging
  if (verbose) std::fprintf(stderr, "%s: exit %d\n%s", kTools[tool], rc, err.str().c_str());
  if (rc < 0 || rc > 2) {
    std::fprintf(stderr, "fuzz_cli: exit code %d\n%s", rc, err.str().c_str());
    std::abort();
  }
  if (rc == 2 && err.str().empty()) {
    std::fprintf(stderr, "fuzz_cli: exit code 2 without a message\n");
    std::abort();
  }
  check_and_restore();
  return 0;
}
