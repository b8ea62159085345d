#pragma once
// A file that grows by whole lines: each line goes to the kernel in one write() on a
// descriptor opened with O_APPEND, so a run killed at any moment leaves only complete
// lines behind (a CSV row is never cut in two).
#include <filesystem>
#include <string_view>

namespace isph::io {

class LineAppender {
 public:
  LineAppender() = default;
  /// Opens (and with truncate, empties) the file. Throws isph::OutputError.
  LineAppender(const std::filesystem::path& path, bool truncate);
  ~LineAppender();
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  LineAppender(LineAppender&& other) noexcept;
  LineAppender& operator=(LineAppender&& other) noexcept;

  /// Appends one line (a '\n' is added). Throws isph::OutputError.
  void line(std::string_view text);

 private:
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace isph::io
