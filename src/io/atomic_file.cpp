#include "isph/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <random>
#include <string>
#include <system_error>

#include "isph/core/error.hpp"

namespace isph::io {
namespace {

namespace fs = std::filesystem;

// generic_category().message() is strerror() text without strerror()'s shared buffer.
std::string errno_text(int err) { return std::generic_category().message(err); }

[[noreturn]] void fail(const std::string& what, const fs::path& path, const std::string& reason) {
  throw OutputError(what + " '" + path.string() + "': " + reason);
}

/// Closes a POSIX descriptor on every path out of a scope, so that an exception
/// between open() and the explicit close() does not leak it.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const { return fd_; }
  /// Closes now and reports the error: close() can be the first place a
  /// delayed write error (NFS, quota) shows up, so it must not be ignored.
  int close_checked() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

/// Opens a new file next to `path` whose name no other writer uses. The name
/// combines the pid with random bits instead of a process-wide counter, so that
/// there is no global state; O_EXCL makes a collision an EEXIST and we retry.
/// mkstemp() is avoided because it creates the file with mode 0600, and output
/// files should get the usual 0666 & ~umask. Returns the descriptor, or -1 with
/// the reason in `error`.
int open_unique_temporary(const fs::path& path, fs::path& temporary, int& error) {
  std::random_device entropy;
  std::mt19937_64 generator(
      (static_cast<std::uint64_t>(entropy()) << 32U) ^ static_cast<std::uint64_t>(entropy()) ^
      static_cast<std::uint64_t>(::getpid()));
  constexpr int attempts = 100;
  error = EEXIST;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    temporary = path;
    temporary += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(generator() % 1'000'000'000U);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    error = errno;
    if (error != EEXIST && error != EINTR) break;
  }
  return -1;
}

/// write() may write less than asked (signals, pipes, some filesystems), so loop.
int write_all(int fd, std::string_view content) {
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return 0;
}

/// Makes the rename itself durable. Failure here is not reported: the data is
/// already in place and visible, and some filesystems refuse fsync on directories.
void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

fs::path directory_of(const fs::path& path) {
  fs::path dir = path.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

}  // namespace

void write_file_atomic(const fs::path& path, std::string_view content) {
  if (path.empty() || !path.has_filename()) fail("cannot write file", path, "not a file name");

  fs::path temporary;
  int open_error = 0;
  FileDescriptor fd(open_unique_temporary(path, temporary, open_error));
  if (fd.get() < 0) fail("cannot write file", path, errno_text(open_error));

  // From here on every failure removes the temporary, so that aborted writes do
  // not litter the output directory.
  const auto abandon = [&](const std::string& reason) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    fail("cannot write file", path, reason);
  };

  if (const int err = write_all(fd.get(), content); err != 0) abandon(errno_text(err));
  // fsync before rename: otherwise a crash shortly after the rename can leave the
  // new name pointing to an empty file on filesystems with delayed allocation.
  if (::fsync(fd.get()) != 0) abandon(errno_text(errno));
  if (const int err = fd.close_checked(); err != 0) abandon(errno_text(err));

  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) abandon(ec.message());
  sync_directory(directory_of(path));
}

void ensure_writable_directory(const fs::path& dir) {
  if (dir.empty()) fail("cannot use output directory", dir, "empty path");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail("cannot create output directory", dir, ec.message());
  if (!fs::is_directory(dir, ec)) fail("cannot use output directory", dir, "not a directory");

  // access(W_OK) would answer for the real uid and ignores read-only mounts or
  // ACL subtleties; creating a file is the only check that cannot be wrong.
  fs::path probe;
  int open_error = 0;
  FileDescriptor fd(open_unique_temporary(dir / ".isph-write-probe", probe, open_error));
  if (fd.get() < 0) fail("cannot write to output directory", dir, errno_text(open_error));
  (void)fd.close_checked();
  if (::unlink(probe.c_str()) != 0) {
    fail("cannot remove probe file in output directory", dir, errno_text(errno));
  }
}

}  // namespace isph::io
