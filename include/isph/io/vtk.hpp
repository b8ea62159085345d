#pragma once
// ParaView output: VTK XML PolyData (.vtp, binary appended data) per frame and a
// .pvd collection that lists the frames as a time series.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "isph/particles/fields.hpp"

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

/// Writes a surface atomically: polygons over the points, each a list of point indices
/// (at least three, counter-clockwise seen from outside). Throws std::invalid_argument for
/// a bad polygon and isph::OutputError when the file cannot be written.
void write_polygons_vtp(const std::filesystem::path& path, const std::vector<std::array<double, 3>>& points,
                        const std::vector<std::vector<std::int64_t>>& polygons);

/// Appends a point-data array for every field of `owner` (anything with for_each_field)
/// that has the field_output role, in the owner's order of its fields, under the field's
/// output name; point k holds the value of index order[k]. A floating-point field becomes
/// a Float64 scalar, a vector field a Float64 vector of 3 components (zero beyond its
/// dimension: the points are 3D), an integer or enumeration field an Int64 array. A field
/// of another length than order (a stage's field that this run does not fill) is not written.
template <class Owner>
void append_point_data(const Owner& owner, const std::vector<std::size_t>& order, std::vector<VtkRealArray>& reals,
                       std::vector<VtkIntArray>& ints) {
  const std::size_t n = order.size();
  owner.for_each_field([&](const Field& field, const auto& a) {
    if (!field.has(field_output) || a.size() != n) return;
    using T = typename std::decay_t<decltype(a)>::value_type;
    if constexpr (std::is_floating_point_v<T>) {
      VtkRealArray r{field.output_name, 1, std::vector<double>(n)};
      for (std::size_t k = 0; k < n; ++k) r.values[k] = static_cast<double>(a[order[k]]);
      reals.push_back(std::move(r));
    } else if constexpr (std::is_integral_v<T> || std::is_enum_v<T>) {
      VtkIntArray r{field.output_name, std::vector<std::int64_t>(n)};
      for (std::size_t k = 0; k < n; ++k) r.values[k] = static_cast<std::int64_t>(a[order[k]]);
      ints.push_back(std::move(r));
    } else {
      constexpr int components = FieldTraits<T>::components;
      static_assert(components <= 3, "a point-data vector has at most 3 components");
      VtkRealArray r{field.output_name, 3, std::vector<double>(3 * n, 0.0)};
      for (std::size_t k = 0; k < n; ++k)
        for (int d = 0; d < components; ++d)
          r.values[3 * k + static_cast<std::size_t>(d)] = static_cast<double>(a[order[k]][d]);
      reals.push_back(std::move(r));
    }
  });
}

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
