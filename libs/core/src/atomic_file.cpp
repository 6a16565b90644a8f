#include "nav/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "nav/core/error.hpp"

namespace nav {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw Error(SourceLocation{path, 0, 0},
              what + (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
}

// "DIR/.NAME.tmp-XXXXXX", created 0644 by mkstemp (which makes it 0600: a log or a picture is
// for everyone who may read the directory). Returns the open descriptor.
int make_temporary(const std::string& path, std::string& tmp) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  tmp = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) fail(path, "cannot create a temporary file beside it", errno);
  if (::fchmod(fd, 0644) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, "cannot write", e);
  }
  return fd;
}

// fsync, close and rename; 0 or the errno of the first step that failed.
int sync_close_rename(int fd, const std::string& tmp, const std::string& path) {
  int failed = 0;
  if (::fsync(fd) != 0) failed = errno;
  if (::close(fd) != 0 && failed == 0) failed = errno;
  if (failed == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) failed = errno;
  return failed;
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view bytes) {
  std::string tmp;
  const int fd = make_temporary(path, tmp);
  std::size_t done = 0;
  int failed = 0;
  while (done < bytes.size() && failed == 0) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) failed = errno != 0 ? errno : EIO;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  if (failed == 0) {
    failed = sync_close_rename(fd, tmp, path);
  } else {
    ::close(fd);
  }
  if (failed != 0) {
    ::unlink(tmp.c_str());
    fail(path, "cannot write", failed);
  }
}

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  const int fd = make_temporary(path_, tmp_);
  ::close(fd);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    ::unlink(tmp_.c_str());
    fail(path_, "cannot write", 0);
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::commit() {
  if (committed_) return;
  out_.close();
  int failed = out_ ? 0 : EIO;
  if (failed == 0) {
    const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CLOEXEC);
    failed = fd < 0 ? errno : sync_close_rename(fd, tmp_, path_);
  }
  if (failed != 0) {
    ::unlink(tmp_.c_str());
    committed_ = true;  // nothing left to remove
    fail(path_, "cannot write", failed);
  }
  committed_ = true;
}

}  // namespace nav
