#include "isph/io/run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <system_error>
#include <utility>

namespace isph::io {

namespace {

namespace fs = std::filesystem;

std::string errno_text(int err) { return std::generic_category().message(err); }

}  // namespace

RunLock::RunLock(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output directory '" + dir.string() + "': " + ec.message());
  const fs::path file = dir / file_name;
  // No O_TRUNC: a run that is refused must leave the holder's file as it is.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) throw OutputError("cannot open the lock file '" + file.string() + "': " + errno_text(errno));
  int rc = 0;
  do {
    rc = ::flock(fd, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      const long pid = holder_pid(dir);
      throw FolderLockedError("output directory '" + dir.string() + "' is in use by another isph run (" +
                              (pid > 0 ? "process " + std::to_string(pid) : std::string("a process")) +
                              " holds the lock on '" + file.string() +
                              "'); wait for that run to end, or write to another directory");
    }
    throw OutputError("cannot lock '" + file.string() + "': " + errno_text(err));
  }
  fd_ = fd;
  // The pid, then the length cut to it: a reader never finds the file empty between the
  // two, and digits of an older, longer pid after the newline are ignored.
  const std::string text = std::to_string(::getpid()) + "\n";
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::pwrite(fd_, text.data() + done, text.size() - done, static_cast<off_t>(done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;  // the lock is held all the same; only the message of a refused run loses the pid
    done += static_cast<std::size_t>(w);
  }
  (void)::ftruncate(fd_, static_cast<off_t>(done));
}

RunLock::~RunLock() { release(); }

RunLock::RunLock(RunLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

RunLock& RunLock::operator=(RunLock&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

void RunLock::release() noexcept {
  if (fd_ < 0) return;
  // Emptied first, so that the file of an unlocked folder names no process.
  (void)::ftruncate(fd_, 0);
  ::close(fd_);  // drops the lock
  fd_ = -1;
}

long RunLock::holder_pid(const fs::path& dir) {
  const int fd = ::open((dir / file_name).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[32] = {};
  const ssize_t got = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  long pid = 0;
  for (ssize_t k = 0; k < got && buf[k] >= '0' && buf[k] <= '9'; ++k) {
    pid = 10 * pid + (buf[k] - '0');
    if (pid > 1'000'000'000L) return 0;
  }
  return pid;
}

}  // namespace isph::io
