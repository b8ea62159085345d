#include "isph/io/vtk.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include "isph/core/error.hpp"
#include "isph/io/atomic_file.hpp"

namespace isph::io {
namespace {

namespace fs = std::filesystem;

/// Attribute values come from user-chosen names (fields, file names); escape the
/// five XML specials so that any name yields a well-formed file.
std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string xml_unescape(std::string_view text) {
  static constexpr std::pair<std::string_view, char> entities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    bool replaced = false;
    if (text[i] == '&') {
      for (const auto& [entity, c] : entities) {
        if (text.substr(i, entity.size()) == entity) {
          out += c;
          i += entity.size();
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += text[i++];
  }
  return out;
}

/// The file declares byte_order="LittleEndian"; writing byte by byte from the
/// integer value makes that true on any host, not just on little-endian ones.
void append_le64(std::string& out, std::uint64_t bits) {
  for (int byte = 0; byte < 8; ++byte) {
    out += static_cast<char>(static_cast<unsigned char>((bits >> (8U * static_cast<unsigned>(byte))) & 0xFFU));
  }
}

/// One array of the appended block: its XML element and the 64-bit values it
/// describes. The values are referenced, not copied, so that a frame of millions
/// of particles is copied only once, into the file image.
struct Block {
  std::string xml;                     ///< <DataArray .../> element up to the offset value
  const void* values = nullptr;        ///< `count` doubles or int64s
  std::size_t count = 0;
  [[nodiscard]] std::size_t bytes() const { return 8 * count; }
};

Block real_block(const std::string& name, int components, const double* values, std::size_t count) {
  return {"<DataArray type=\"Float64\" Name=\"" + xml_escape(name) + "\" NumberOfComponents=\"" +
              std::to_string(components) + "\" format=\"appended\" offset=\"",
          values, count};
}

Block int_block(const std::string& name, const std::int64_t* values, std::size_t count) {
  return {"<DataArray type=\"Int64\" Name=\"" + xml_escape(name) +
              "\" NumberOfComponents=\"1\" format=\"appended\" offset=\"",
          values, count};
}

/// Appends the byte count and the values as little-endian bytes. On little-endian
/// hosts that is the memory image, copied in one go.
void append_payload(std::string& out, const Block& block) {
  append_le64(out, block.bytes());
  if (block.count == 0) return;
  if constexpr (std::endian::native == std::endian::little) {
    out.append(static_cast<const char*>(block.values), 8 * block.count);
  } else {
    const auto* bytes = static_cast<const unsigned char*>(block.values);
    for (std::size_t i = 0; i < block.count; ++i) {
      std::uint64_t word = 0;
      std::memcpy(&word, bytes + 8 * i, 8);
      append_le64(out, word);
    }
  }
}

void check_arrays(std::size_t n, const std::vector<VtkRealArray>& reals, const std::vector<VtkIntArray>& ints) {
  // ParaView silently drops or mislabels arrays with duplicate names; refuse them.
  std::set<std::string> names;
  const auto check_name = [&](const std::string& name) {
    if (name.empty()) throw std::invalid_argument("write_vtp: a point-data array has an empty name");
    if (!names.insert(name).second) throw std::invalid_argument("write_vtp: duplicate array name '" + name + "'");
  };
  for (const auto& a : reals) {
    check_name(a.name);
    if (a.components < 1) {
      throw std::invalid_argument("write_vtp: array '" + a.name + "' has " + std::to_string(a.components) +
                                  " components");
    }
    if (a.values.size() != n * static_cast<std::size_t>(a.components)) {
      throw std::invalid_argument("write_vtp: array '" + a.name + "' has " + std::to_string(a.values.size()) +
                                  " values, expected " + std::to_string(n) + " points x " +
                                  std::to_string(a.components) + " components");
    }
  }
  for (const auto& a : ints) {
    check_name(a.name);
    if (a.values.size() != n) {
      throw std::invalid_argument("write_vtp: array '" + a.name + "' has " + std::to_string(a.values.size()) +
                                  " values, expected " + std::to_string(n));
    }
  }
}

/// Shortest text that reads back to the same double, so that a restarted run
/// compares times in the .pvd exactly with the times it computes.
std::string format_time(double t) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, t);
  return std::string(buffer, result.ptr);
}

/// Finds attribute `name` inside one element's text; false when it is absent.
bool find_attribute(std::string_view element, std::string_view name, std::string& value) {
  // Look for ` name="` so that e.g. "file" does not match inside "somefile".
  std::string key;
  key.reserve(name.size() + 3);
  key.append(" ").append(name).append("=\"");
  const std::size_t start = element.find(key);
  if (start == std::string_view::npos) return false;
  const std::size_t begin = start + key.size();
  const std::size_t end = element.find('"', begin);
  if (end == std::string_view::npos) return false;
  value = xml_unescape(element.substr(begin, end - begin));
  return true;
}

}  // namespace

namespace {

/// One PolyData piece: the points, their point data, and cells of one kind ("Verts" or
/// "Polys") given as VTK's connectivity and offsets arrays.
void write_polydata(const fs::path& path, const std::vector<std::array<double, 3>>& points,
                    const std::vector<VtkRealArray>& reals, const std::vector<VtkIntArray>& ints,
                    const std::string& cell_kind, const std::vector<std::int64_t>& connectivity,
                    const std::vector<std::int64_t>& offsets) {
  const std::size_t n = points.size();
  check_arrays(n, reals, ints);

  std::vector<Block> point_data;
  point_data.reserve(reals.size() + ints.size());
  for (const auto& a : reals) point_data.push_back(real_block(a.name, a.components, a.values.data(), a.values.size()));
  for (const auto& a : ints) point_data.push_back(int_block(a.name, a.values.data(), a.values.size()));

  // Flattened explicitly rather than reinterpreting the vector of arrays, which
  // would rely on std::array having no padding.
  std::vector<double> coordinates;
  coordinates.reserve(3 * n);
  for (const auto& p : points) coordinates.insert(coordinates.end(), p.begin(), p.end());
  const Block point_block = real_block("Points", 3, coordinates.data(), coordinates.size());
  const Block connectivity_block = int_block("connectivity", connectivity.data(), connectivity.size());
  const Block offsets_block = int_block("offsets", offsets.data(), offsets.size());

  // Offsets count from the byte after the '_' marker; each array there is its
  // UInt64 byte count followed by the bytes.
  std::size_t offset = 0;
  const auto element = [&](const Block& block) {
    std::string text = "        " + block.xml + std::to_string(offset) + "\"/>\n";
    offset += 8 + block.bytes();
    return text;
  };

  const std::string cells = std::to_string(offsets.size());
  const bool verts = cell_kind == "Verts";
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "  <PolyData>\n";
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" + (verts ? cells : "0") +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" + (verts ? "0" : cells) + "\">\n";
  xml += "      <PointData>\n";
  for (const auto& block : point_data) xml += element(block);
  xml += "      </PointData>\n";
  xml += "      <Points>\n";
  xml += element(point_block);
  xml += "      </Points>\n";
  xml += "      <" + cell_kind + ">\n";
  xml += element(connectivity_block);
  xml += element(offsets_block);
  xml += "      </" + cell_kind + ">\n";
  xml += "    </Piece>\n";
  xml += "  </PolyData>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";

  // The payload dominates the file; reserve once so that large frames are not
  // copied over and over while the string grows.
  static constexpr std::string_view tail = "\n  </AppendedData>\n</VTKFile>\n";
  xml.reserve(xml.size() + offset + tail.size());  // offset is now the payload size
  for (const auto& block : point_data) append_payload(xml, block);
  append_payload(xml, point_block);
  append_payload(xml, connectivity_block);
  append_payload(xml, offsets_block);
  xml += tail;

  write_file_atomic(path, xml);
}

}  // namespace

void write_vtp(const fs::path& path, const std::vector<std::array<double, 3>>& points,
               const std::vector<VtkRealArray>& reals, const std::vector<VtkIntArray>& ints) {
  // One vertex cell per point: without cells ParaView loads the points but its
  // default Surface representation draws nothing.
  const std::size_t n = points.size();
  std::vector<std::int64_t> connectivity(n);
  std::vector<std::int64_t> offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  write_polydata(path, points, reals, ints, "Verts", connectivity, offsets);
}

void write_polygons_vtp(const fs::path& path, const std::vector<std::array<double, 3>>& points,
                        const std::vector<std::vector<std::int64_t>>& polygons) {
  std::vector<std::int64_t> connectivity, offsets;
  offsets.reserve(polygons.size());
  for (const auto& poly : polygons) {
    if (poly.size() < 3) throw std::invalid_argument("write_polygons_vtp: a polygon needs 3 points or more");
    for (const auto k : poly) {
      if (k < 0 || static_cast<std::size_t>(k) >= points.size())
        throw std::invalid_argument("write_polygons_vtp: a polygon names point " + std::to_string(k) + " of " +
                                    std::to_string(points.size()));
      connectivity.push_back(k);
    }
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  write_polydata(path, points, {}, {}, "Polys", connectivity, offsets);
}

PvdSeries::PvdSeries(fs::path pvd_path) : path_(std::move(pvd_path)) {}

void PvdSeries::add(double time, const std::string& file) {
  if (!std::isfinite(time)) throw std::invalid_argument("PvdSeries::add: time of '" + file + "' is not finite");
  // A file holds one frame: when a restarted run rewrites a frame, the old entry
  // must go, or ParaView would show two timesteps reading the same file.
  std::erase_if(entries_, [&](const auto& entry) { return entry.second == file; });
  entries_.emplace_back(time, file);
  write();
}

void PvdSeries::load_existing(double up_to_time) {
  std::error_code ec;
  if (!fs::exists(path_, ec)) {  // a run restarted before its first frame
    entries_.clear();
    return;
  }

  std::ifstream in(path_, std::ios::binary);
  std::ostringstream text_stream;
  text_stream << in.rdbuf();
  if (!in) throw OutputError("cannot read ParaView series '" + path_.string() + "'");
  const std::string text = text_stream.str();

  const auto malformed = [&](const std::string& what) {
    return OutputError("cannot read ParaView series '" + path_.string() + "': " + what);
  };
  // Parsed into a local list so that a malformed file leaves this object as it was.
  std::vector<std::pair<double, std::string>> kept;
  std::size_t dropped = 0;
  for (std::size_t pos = text.find("<DataSet"); pos != std::string::npos; pos = text.find("<DataSet", pos)) {
    const std::size_t end = text.find('>', pos);
    if (end == std::string::npos) throw malformed("unterminated DataSet element");
    const std::string_view element(text.data() + pos, end - pos);
    pos = end;

    std::string time_text;
    std::string file;
    if (!find_attribute(element, "timestep", time_text) || !find_attribute(element, "file", file)) {
      throw malformed("DataSet without timestep or file");
    }
    double time = 0.0;
    const auto [ptr, err] = std::from_chars(time_text.data(), time_text.data() + time_text.size(), time);
    if (err != std::errc() || ptr != time_text.data() + time_text.size()) {
      throw malformed("bad timestep '" + time_text + "'");
    }
    if (time <= up_to_time) {
      kept.emplace_back(time, std::move(file));
    } else {
      ++dropped;
    }
  }
  entries_ = std::move(kept);
  // Frames after the restart time belong to the abandoned continuation; list
  // them no longer so that the series on disk matches this run.
  if (dropped > 0) write();
}

void PvdSeries::write() const {
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "  <Collection>\n";
  for (const auto& [time, file] : entries_) {
    xml += "    <DataSet timestep=\"" + format_time(time) + "\" group=\"\" part=\"0\" file=\"" + xml_escape(file) +
           "\"/>\n";
  }
  xml += "  </Collection>\n";
  xml += "</VTKFile>\n";
  write_file_atomic(path_, xml);
}

}  // namespace isph::io
