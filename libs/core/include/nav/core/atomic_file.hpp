#pragma once
// Files that appear under their name complete or not at all: written to a temporary file in the
// same directory (so the rename cannot cross file systems), flushed to disk, then renamed over
// the target. A failure removes the temporary file and throws nav::Error naming the target.

#include <fstream>
#include <string>
#include <string_view>

namespace nav {

/// Writes `bytes` to `path` atomically (mode 0644). A previous file at `path` is replaced whole
/// or left as it was.
void write_file_atomic(const std::string& path, std::string_view bytes);

/// A file written in pieces (a log during a run) that appears under `path` only on commit().
/// Destroyed without commit() (a failed run, an exception), it removes its temporary file.
class AtomicFileWriter {
 public:
  /// Creates the temporary file beside `path`; throws nav::Error when it cannot.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temporary_path() const { return tmp_; }

  /// Flushes, syncs and renames the file into place; throws nav::Error (the temporary file is
  /// removed) when any step fails.
  void commit();

 private:
  std::string path_;
  std::string tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace nav
