#pragma once
// Shared by the libFuzzer harnesses (docs/testing.md): a private scratch directory, writing an
// input to a file for the loaders that take a path, and the one rule of every harness: a
// nav::Error is the documented answer to bad input, anything else escaping is a bug.

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "nav/core/error.hpp"

namespace nav::fuzz {

/// A directory of this process's own under $TMPDIR (removed at exit), created on first use.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != 0 ? tmp : "/tmp") + "/tablenav-fuzz-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

/// Writes `bytes` to `path` (truncating); aborts on failure: the harness, not the input, broke.
inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    std::perror(path.c_str());
    std::abort();
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      std::perror(path.c_str());
      std::abort();
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

/// The input as a file in the scratch directory (one name per harness, rewritten per input).
inline std::string input_file(const char* name, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = scratch_dir() / name;
  write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  return path.string();
}

/// Runs `body`; a nav::Error must carry a message, any other exception propagates (libFuzzer
/// reports the abort of an uncaught exception as a crash).
template <typename Body>
void expect_only_nav_errors(Body&& body) {
  try {
    body();
  } catch (const nav::Error& e) {
    if (std::string_view(e.what()).empty()) std::abort();
  }
}

}  // namespace nav::fuzz
