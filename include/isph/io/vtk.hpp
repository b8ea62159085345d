#pragma once
// ParaView output: VTK XML PolyData (.vtp, binary appended data) per frame and a
// .pvd collection that lists the frames as a time series.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace isph::io {

/// A point-data array of doubles with 1 (scalar) or 3 (vector) components.
struct VtkRealArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  ///< size = points * components
};

/// A point-data array of integers (kind, body, flags, ids), written as Int64.
struct VtkIntArray {
  std::string name;
  std::vector<std::int64_t> values;  ///< size = points
};

/// Writes one frame atomically (temporary file, then rename). Points are 3D; a 2D
/// run writes z = 0. Throws isph::OutputError.
void write_vtp(const std::filesystem::path& path, const std::vector<std::array<double, 3>>& points,
               const std::vector<VtkRealArray>& reals, const std::vector<VtkIntArray>& ints);

/// The ParaView time series. Every add() rewrites the .pvd atomically, so that the
/// file on disk is always complete and lists only frames that exist.
class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path pvd_path);
  /// `file` is relative to the directory of the .pvd file.
  void add(double time, const std::string& file);
  /// Re-reads an existing .pvd written by this class (for a restarted run), keeping
  /// the entries with time <= up_to_time.
  void load_existing(double up_to_time);
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  void write() const;
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace isph::io
