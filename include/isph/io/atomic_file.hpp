#pragma once
// Files are written to a temporary name in the same directory and renamed into
// place, so that a kill at any moment leaves either the old file or the new one,
// never a truncated one.
#include <filesystem>
#include <string_view>

namespace isph::io {

/// Writes `content` to `path` atomically. Throws isph::OutputError naming the path.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Creates `dir` (and parents) and checks it can be written; throws isph::OutputError.
void ensure_writable_directory(const std::filesystem::path& dir);

}  // namespace isph::io
