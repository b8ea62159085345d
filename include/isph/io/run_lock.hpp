#pragma once
// One run per output folder. A run holds an exclusive advisory lock (flock(2), LOCK_EX |
// LOCK_NB) on DIR/.isph.lock for as long as it writes in DIR, and a second run aimed at
// the folder is refused at once instead of interleaving its rows and frames with the
// first one's. The kernel drops the lock when the holder's descriptor closes, however the
// process ends (kill -9 included): a folder left by a finished or killed run is never
// locked, and no stale lock needs cleaning up. While the lock is held the file holds the
// holder's pid, for the message of the run that is refused; it is emptied on release.
// The file itself stays: removing it would let a run that opened it just before the
// removal lock the old file while a third run locks a new one.
#include <filesystem>
#include <string>

#include "isph/core/error.hpp"

namespace isph::io {

/// The output folder is locked by another run. An OutputError (the command-line tool
/// maps it to exit code 3, "output cannot be written").
class FolderLockedError : public OutputError {
 public:
  using OutputError::OutputError;
};

class RunLock {
 public:
  static constexpr const char* file_name = ".isph.lock";

  RunLock() = default;
  /// Creates `dir` if needed and takes its lock. Throws FolderLockedError (naming the
  /// holder's pid) when another open lock holds it, OutputError when the folder or the
  /// lock file cannot be made. Nothing in `dir` but the lock file is created or changed,
  /// and a refused run leaves the holder's lock file as it was.
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;

  [[nodiscard]] bool held() const { return fd_ >= 0; }

  /// The pid the lock file of `dir` names, or 0 when it names none (no file, empty,
  /// unreadable). Only meaningful while the folder is locked.
  static long holder_pid(const std::filesystem::path& dir);

 private:
  void release() noexcept;
  int fd_ = -1;
};

}  // namespace isph::io
