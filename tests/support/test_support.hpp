#pragma once
// Helpers shared by the test programs.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace nav::test {

/// Randomized tests run `count` cases by default and ten times as many when the environment
/// sets NAV_LONG_TESTS=1 (the opt-in long run the acceptance counts refer to).
inline int scaled(int count) {
  const char* env = std::getenv("NAV_LONG_TESTS");
  return (env != nullptr && std::string(env) == "1") ? count * 10 : count;
}

/// Absolute path of a file in the source tree (maps/, tests/fixtures/ ...).
inline std::string source_path(const std::string& relative) {
  return std::string(NAV_SOURCE_DIR) + "/" + relative;
}

/// The whole file as bytes ("" if it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replaces the file's contents with `bytes`.
inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

/// A fresh directory under the test temp dir, removed when it goes out of scope. The name
/// carries the process id: suites built in several trees may run at once on one machine.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace nav::test
