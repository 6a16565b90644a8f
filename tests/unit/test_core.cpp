// nav::core: the atomic file writer every tool writes its outputs with.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "nav/core/atomic_file.hpp"
#include "nav/core/error.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nav::test::read_file;
using nav::test::ScratchDir;

namespace {

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const nav::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(WriteFileAtomic, WritesAndReplacesWhole) {
  const ScratchDir dir("core-atomic");
  const std::string path = (dir.path() / "a.csv").string();
  nav::write_file_atomic(path, "x,y\n1,2\n");
  nav::write_file_atomic(path, "x,y\n3,4\n");
  EXPECT_EQ(read_file(path), "x,y\n3,4\n");
  EXPECT_EQ(entries(dir.path()), 1U);  // no temporary file left
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644U);
  nav::write_file_atomic(path, "");
  EXPECT_EQ(read_file(path), "");
}

TEST(WriteFileAtomic, MissingDirectoryNamesTheFile) {
  const ScratchDir dir("core-atomic-missing");
  const std::string path = (dir.path() / "no" / "b.csv").string();
  const std::string what = message_of([&] { nav::write_file_atomic(path, "x"); });
  EXPECT_EQ(what.rfind(path + ": error: cannot create a temporary file beside it", 0), 0U) << what;
  EXPECT_EQ(entries(dir.path()), 0U);
}

TEST(WriteFileAtomic, FailedRenameLeavesNoTemporaryFile) {
  // The target is a non-empty directory: the temporary file is written, the rename fails.
  const ScratchDir dir("core-atomic-rename");
  const fs::path target = dir.path() / "out.png";
  fs::create_directory(target);
  nav::test::write_file(target / "keep", "k");
  const std::string what = message_of([&] { nav::write_file_atomic(target.string(), "x"); });
  EXPECT_NE(what.find(target.string() + ": error: cannot write"), std::string::npos) << what;
  EXPECT_EQ(entries(dir.path()), 1U);  // only the directory itself
  EXPECT_EQ(read_file(target / "keep"), "k");
}

TEST(WriteFileAtomic, UnwritableDirectoryLeavesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  const ScratchDir dir("core-atomic-readonly");
  const fs::path ro = dir.path() / "ro";
  fs::create_directory(ro);
  nav::test::write_file(ro / "old.csv", "old");
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(nav::write_file_atomic((ro / "old.csv").string(), "new"), nav::Error);
  fs::permissions(ro, fs::perms::owner_all);
  EXPECT_EQ(entries(ro), 1U);
  EXPECT_EQ(read_file(ro / "old.csv"), "old");
}

TEST(AtomicFileWriter, AppearsOnlyOnCommit) {
  const ScratchDir dir("core-atomic-writer");
  const fs::path path = dir.path() / "run.csv";
  {
    nav::AtomicFileWriter w(path.string());
    w.stream() << "t_s\n0.0\n";
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(w.temporary_path()));
    EXPECT_EQ(fs::path(w.temporary_path()).parent_path(), dir.path());
    w.commit();
  }
  EXPECT_EQ(read_file(path), "t_s\n0.0\n");
  EXPECT_EQ(entries(dir.path()), 1U);
}

TEST(AtomicFileWriter, DroppedWithoutCommitLeavesThePreviousFile) {
  const ScratchDir dir("core-atomic-dropped");
  const fs::path path = dir.path() / "run.csv";
  nav::test::write_file(path, "previous");
  {
    nav::AtomicFileWriter w(path.string());
    w.stream() << "half a run";
  }  // e.g. an exception during the run
  EXPECT_EQ(read_file(path), "previous");
  EXPECT_EQ(entries(dir.path()), 1U);
}

TEST(AtomicFileWriter, FailedCommitRemovesTheTemporaryFile) {
  const ScratchDir dir("core-atomic-commit");
  const fs::path target = dir.path() / "log.csv";
  nav::AtomicFileWriter w(target.string());
  w.stream() << "rows";
  fs::create_directory(target);  // now the rename must fail
  nav::test::write_file(target / "keep", "k");
  EXPECT_THROW(w.commit(), nav::Error);
  EXPECT_EQ(entries(dir.path()), 1U);
  EXPECT_THROW(nav::AtomicFileWriter((dir.path() / "no" / "x.csv").string()), nav::Error);
}
