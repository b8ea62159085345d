#include "isph/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include "../support/temp_dir.hpp"
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "isph/core/error.hpp"

namespace fs = std::filesystem;
using isph::OutputError;
using isph::io::ensure_writable_directory;
using isph::io::write_file_atomic;

namespace {

/// A fresh directory per test, removed afterwards, so tests can count its entries.
class AtomicFileTest : public isph::test::TempDirTest {};

using isph::test::read_all;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

}  // namespace

TEST_F(AtomicFileTest, ContentReadsBackExactlyIncludingBinaryBytes) {
  std::string content = "first line\nsecond line\n";
  content += std::string("\0\xff\x01\r\n", 5);
  for (int i = 0; i < 100000; ++i) content += static_cast<char>(i * 7);
  const fs::path target = dir_ / "data.bin";
  write_file_atomic(target, content);
  EXPECT_EQ(read_all(target), content);
}

TEST_F(AtomicFileTest, EmptyContentGivesEmptyFile) {
  const fs::path target = dir_ / "empty.txt";
  write_file_atomic(target, "");
  ASSERT_TRUE(fs::exists(target));
  EXPECT_EQ(fs::file_size(target), 0U);
}

TEST_F(AtomicFileTest, LeavesNoTemporaryFiles) {
  for (int i = 0; i < 20; ++i) write_file_atomic(dir_ / "a.txt", "frame " + std::to_string(i));
  write_file_atomic(dir_ / "b.txt", "other");
  auto names = entries(dir_);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.txt", "b.txt"}));
}

TEST_F(AtomicFileTest, OverwriteReplacesWholeContent) {
  const fs::path target = dir_ / "out.txt";
  write_file_atomic(target, std::string(10000, 'x'));
  write_file_atomic(target, "short");
  EXPECT_EQ(read_all(target), "short");  // no tail of the longer old file
}

TEST_F(AtomicFileTest, RelativePathInCurrentDirectory) {
  const fs::path saved = fs::current_path();
  fs::current_path(dir_);
  write_file_atomic("relative.txt", "here");
  fs::current_path(saved);
  EXPECT_EQ(read_all(dir_ / "relative.txt"), "here");
}

TEST_F(AtomicFileTest, ImpossiblePathThrowsOutputErrorNamingPath) {
  // A path below a regular file fails even for root, unlike a chmod'ed directory.
  const fs::path blocker = dir_ / "regular_file";
  write_file_atomic(blocker, "not a directory");
  const fs::path target = blocker / "sub" / "out.txt";
  try {
    write_file_atomic(target, "data");
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(target.string()), std::string::npos) << message;
    EXPECT_NE(message.find("Not a directory"), std::string::npos) << message;
  }
}

TEST_F(AtomicFileTest, FailedRenameRemovesTemporary) {
  // Renaming a file onto a non-empty directory fails after the temporary exists.
  const fs::path target = dir_ / "occupied";
  fs::create_directories(target / "inside");
  EXPECT_THROW(write_file_atomic(target, "data"), OutputError);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"occupied"});
}

TEST_F(AtomicFileTest, EnsureWritableDirectoryCreatesTreeAndLeavesItEmpty) {
  const fs::path nested = dir_ / "a" / "b" / "c";
  ensure_writable_directory(nested);
  EXPECT_TRUE(fs::is_directory(nested));
  EXPECT_TRUE(fs::is_empty(nested));  // the probe file is gone
  ensure_writable_directory(nested);  // an existing directory is fine too
  EXPECT_TRUE(fs::is_empty(nested));
}

TEST_F(AtomicFileTest, EnsureWritableDirectoryFailsBelowRegularFile) {
  const fs::path blocker = dir_ / "regular_file";
  write_file_atomic(blocker, "x");
  const fs::path wanted = blocker / "sub";
  try {
    ensure_writable_directory(wanted);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'" + wanted.string() + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("output directory"), std::string::npos) << message;
  }
}

TEST_F(AtomicFileTest, EnsureWritableDirectoryReportsPermissionDenied) {
  // root bypasses permission bits, so this check means something only for others.
  if (::geteuid() == 0) GTEST_SKIP() << "running as root";
  const fs::path locked = dir_ / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  try {
    ensure_writable_directory(locked);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write to output directory '" + locked.string() + "': Permission denied");
  }
  fs::permissions(locked, fs::perms::owner_all);
}

TEST_F(AtomicFileTest, EnsureWritableDirectoryRejectsRegularFile) {
  const fs::path file = dir_ / "plain";
  write_file_atomic(file, "x");
  EXPECT_THROW(ensure_writable_directory(file), OutputError);
}
