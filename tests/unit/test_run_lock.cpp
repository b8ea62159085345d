// The output folder's lock (include/isph/io/run_lock.hpp): one holder at a time, the
// holder's pid in the lock file for the refused run's message, a refused run that leaves
// the file as it was, and a lock that goes with its holder. flock(2) locks belong to an
// open file description, so a second RunLock in the same process is refused just as
// another process's would be. A lock freed by a killed process: tests/cli_integrity.sh.
#include "isph/io/run_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "../support/temp_dir.hpp"

using namespace isph;

namespace {

class RunLocks : public test::TempDirTest {};

}  // namespace

TEST_F(RunLocks, CreatesTheFolderAndNamesItsHolder) {
  const auto out = dir_ / "a" / "b";
  io::RunLock lock(out);
  EXPECT_TRUE(lock.held());
  EXPECT_TRUE(std::filesystem::is_directory(out));
  EXPECT_EQ(test::read_all(out / io::RunLock::file_name), std::to_string(::getpid()) + "\n");
  EXPECT_EQ(io::RunLock::holder_pid(out), static_cast<long>(::getpid()));
}

TEST_F(RunLocks, ASecondLockIsRefusedNamingTheHolderAndChangesNothing) {
  io::RunLock first(dir_);
  const auto before = test::read_all(dir_ / io::RunLock::file_name);
  try {
    io::RunLock second(dir_);
    FAIL() << "a second lock on a locked folder was taken";
  } catch (const io::FolderLockedError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("in use by another isph run (process " + std::to_string(::getpid())), std::string::npos)
        << what;
    EXPECT_NE(what.find(io::RunLock::file_name), std::string::npos) << what;
  }
  EXPECT_EQ(test::read_all(dir_ / io::RunLock::file_name), before);
  // An OutputError: exit code 3 in the command-line tool.
  EXPECT_THROW(io::RunLock{dir_}, OutputError);
}

TEST_F(RunLocks, IsReleasedWithItsHolderAndEmptied) {
  {
    io::RunLock first(dir_);
  }
  EXPECT_EQ(test::read_all(dir_ / io::RunLock::file_name), "");
  EXPECT_EQ(io::RunLock::holder_pid(dir_), 0);
  io::RunLock again(dir_);
  EXPECT_TRUE(again.held());
}

TEST_F(RunLocks, MovesWithItsOwner) {
  io::RunLock a(dir_);
  io::RunLock b(std::move(a));
  EXPECT_FALSE(a.held());  // NOLINT(bugprone-use-after-move): a moved-from lock holds nothing
  EXPECT_TRUE(b.held());
  EXPECT_THROW(io::RunLock{dir_}, io::FolderLockedError);
  io::RunLock c;
  c = std::move(b);
  EXPECT_THROW(io::RunLock{dir_}, io::FolderLockedError);
  c = io::RunLock();
  EXPECT_NO_THROW(io::RunLock{dir_});
}

TEST_F(RunLocks, AnUnwritableFolderIsAnOutputError) {
  const auto file = dir_ / "a_file";
  { std::ofstream(file) << "x"; }
  try {
    io::RunLock lock(file / "sub");
    FAIL() << "a folder under a file was locked";
  } catch (const io::FolderLockedError&) {
    FAIL() << "reported as locked";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("a_file/sub"), std::string::npos) << e.what();
  }
}
