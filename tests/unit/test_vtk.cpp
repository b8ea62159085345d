#include "isph/io/vtk.hpp"

#include <gtest/gtest.h>

#include "../support/temp_dir.hpp"
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "isph/core/error.hpp"
#include "isph/io/checkpoint.hpp"
#include "isph/geometry/extrude.hpp"
#include "isph/particles/particles.hpp"
#include "isph/run/runner.hpp"

namespace fs = std::filesystem;
using isph::io::PvdSeries;
using isph::io::VtkIntArray;
using isph::io::VtkRealArray;
using isph::io::write_vtp;

namespace {

class VtkTest : public isph::test::TempDirTest {};

using isph::test::read_all;

std::string attribute(const std::string& element, const std::string& name) {
  const std::regex re("\\b" + name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(element, m, re) ? m[1].str() : std::string("<missing>");
}

std::uint64_t read_le64(const std::string& bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8U) | static_cast<unsigned char>(bytes.at(at + static_cast<std::size_t>(i)));
  return v;
}

/// One DataArray as found in the file: its attributes and its decoded payload.
struct ParsedArray {
  std::string type;
  int components = 0;
  std::vector<std::uint64_t> words;  ///< raw 64-bit little-endian words
  std::vector<double> doubles() const {
    std::vector<double> out;
    for (const auto w : words) out.push_back(std::bit_cast<double>(w));
    return out;
  }
  std::vector<std::int64_t> ints() const {
    std::vector<std::int64_t> out;
    for (const auto w : words) out.push_back(std::bit_cast<std::int64_t>(w));
    return out;
  }
};

/// An independent reader of what write_vtp produces: the XML header gives names,
/// types and offsets; the appended block after '_' holds, per array, a UInt64
/// byte count followed by the data.
struct ParsedVtp {
  std::string header;
  std::size_t points = 0;
  std::map<std::string, ParsedArray> arrays;
  std::vector<std::string> order;  ///< array names in header order
};

ParsedVtp parse_vtp(const fs::path& path) {
  const std::string file = read_all(path);
  ParsedVtp out;
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const std::size_t appended = file.find(marker);
  if (appended == std::string::npos) throw std::runtime_error("no AppendedData");
  const std::size_t underscore = file.find('_', appended + marker.size());
  if (underscore == std::string::npos) throw std::runtime_error("no '_' marker");
  const std::size_t data = underscore + 1;
  out.header = file.substr(0, appended);

  const std::regex piece_re("<Piece[^>]*>");
  std::smatch piece;
  if (!std::regex_search(out.header, piece, piece_re)) throw std::runtime_error("no Piece");
  out.points = std::stoull(attribute(piece.str(), "NumberOfPoints"));

  std::size_t payload_end = data;
  const std::regex array_re("<DataArray[^>]*/>");
  for (auto it = std::sregex_iterator(out.header.begin(), out.header.end(), array_re); it != std::sregex_iterator();
       ++it) {
    const std::string element = it->str();
    EXPECT_EQ(attribute(element, "format"), "appended") << element;
    ParsedArray a;
    a.type = attribute(element, "type");
    const std::string nc = attribute(element, "NumberOfComponents");
    a.components = nc == "<missing>" ? 1 : std::stoi(nc);
    const std::size_t at = data + std::stoull(attribute(element, "offset"));
    const std::uint64_t bytes = read_le64(file, at);
    EXPECT_EQ(bytes % 8, 0U);
    for (std::uint64_t k = 0; k < bytes / 8; ++k) a.words.push_back(read_le64(file, at + 8 + 8 * k));
    payload_end = std::max<std::size_t>(payload_end, at + 8 + bytes);
    const std::string name = attribute(element, "Name");
    out.order.push_back(name);
    out.arrays[name] = a;
  }
  // The payload must end exactly where the closing tags begin: a wrong size or
  // offset anywhere would shift this.
  EXPECT_EQ(file.substr(payload_end), "\n  </AppendedData>\n</VTKFile>\n");
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

/// The particle set with one field more, declared as a new field of Particles would be:
/// one line, its roles saying that the frames write it and the checkpoint keeps it.
struct WithTemperature {
  isph::Particles<2> particles;
  std::vector<double> temperature;
  template <class Self, class F>
  static void each_field(Self& s, F& f) {
    s.particles.for_each_field(f);
    f(isph::Field{"T", isph::field_output | isph::field_state, "temperature"}, s.temperature);
  }
  template <class F>
  void for_each_field(F&& f) {
    each_field(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    each_field(*this, f);
  }
};

WithTemperature three_particles() {
  WithTemperature w;
  for (int i = 0; i < 3; ++i) {
    w.particles.add(isph::Vec2(0.1 * i, -0.2 * i), isph::Vec2(1.0 + i, -2.0 * i), 1.0, 1000.0 + i,
                    static_cast<isph::Kind>(i), i - 1);
    w.particles.p[static_cast<std::size_t>(i)] = 10.0 * i;
    w.temperature.push_back(293.15 + 0.5 * i);
  }
  w.particles.free_surface[1] = 1;
  w.particles.id = {2, 0, 1};
  return w;
}

}  // namespace

TEST_F(VtkTest, ParticleFieldsWithTheOutputRoleAreThePointData) {
  const auto w = three_particles();
  const std::vector<std::size_t> order = w.particles.by_id();  // 1, 2, 0
  std::vector<VtkRealArray> reals;
  std::vector<VtkIntArray> ints;
  isph::io::append_point_data(w.particles, order, reals, ints);
  // The particles' own fields, in the order frames have always had (speed aside: derived).
  std::vector<std::string> names;
  for (const auto& a : reals) names.push_back(a.name);
  for (const auto& a : ints) names.push_back(a.name);
  EXPECT_EQ(names, (std::vector<std::string>{"velocity", "pressure", "density", "kind", "body", "free_surface", "id"}));

  // A field added to the registry with the output role is point data too, by its output name.
  reals.clear();
  ints.clear();
  isph::io::append_point_data(w, order, reals, ints);
  ASSERT_EQ(reals.size(), 4u);
  EXPECT_EQ(reals.back().name, "temperature");
  std::vector<std::array<double, 3>> points;
  for (const std::size_t i : order) points.push_back({w.particles.x[i].x(), w.particles.x[i].y(), 0.0});
  const auto file = dir_ / "frame.vtp";
  write_vtp(file, points, reals, ints);
  const ParsedVtp parsed = parse_vtp(file);
  ASSERT_EQ(parsed.arrays.count("temperature"), 1u);
  const auto& t = parsed.arrays.at("temperature");
  EXPECT_EQ(t.type, "Float64");
  EXPECT_EQ(t.components, 1);
  EXPECT_TRUE(same_bits(t.doubles(), {w.temperature[1], w.temperature[2], w.temperature[0]}));
  const auto& v = parsed.arrays.at("velocity");
  EXPECT_EQ(v.components, 3);
  std::vector<double> velocity;  // padded with z = 0, as the points are
  for (const std::size_t i : order) velocity.insert(velocity.end(), {w.particles.v[i].x(), w.particles.v[i].y(), 0.0});
  EXPECT_TRUE(same_bits(v.doubles(), velocity));
  EXPECT_EQ(parsed.arrays.at("kind").ints(), (std::vector<std::int64_t>{1, 2, 0}));
  EXPECT_EQ(parsed.arrays.at("free_surface").ints(), (std::vector<std::int64_t>{1, 0, 0}));
  EXPECT_EQ(parsed.arrays.at("id").ints(), (std::vector<std::int64_t>{0, 1, 2}));
}

TEST_F(VtkTest, ParticleFieldsWithTheStateRoleRoundTripThroughACheckpoint) {
  const auto w = three_particles();
  isph::io::Checkpoint c;
  c.state = isph::io::save_state(w);
  std::vector<std::string> names;
  for (const auto& s : c.state) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "v", "p", "id", "T"}));
  c.resolved_case = "[case]\n";
  const auto file = dir_ / "checkpoint.bin";
  isph::io::write_checkpoint(file, c);
  WithTemperature back;
  isph::io::load_state(back, isph::io::read_checkpoint(file, 3, isph::io::state_layout(back)));
  EXPECT_EQ(back.temperature, w.temperature);
  EXPECT_EQ(back.particles.x, w.particles.x);
  EXPECT_EQ(back.particles.v, w.particles.v);
  EXPECT_EQ(back.particles.p, w.particles.p);
  EXPECT_EQ(back.particles.id, w.particles.id);
  EXPECT_TRUE(back.particles.rho.empty());  // output only: not restart state
  // Its section is checked like the others: a flipped bit in it is refused, naming it.
  std::string bytes = read_all(file);
  const std::size_t at = bytes.size() - 4 - 4 - 8;  // in T, before its CRC and the empty Verlet section's
  bytes[at] = static_cast<char>(static_cast<unsigned char>(bytes[at]) ^ 1U);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    isph::io::read_checkpoint(file, 3, isph::io::state_layout(back));
    FAIL() << "a damaged field section was read";
  } catch (const isph::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("section 'T': damaged"), std::string::npos) << e.what();
  }
}

TEST_F(VtkTest, FrameRoundTripsExactly) {
  const std::vector<std::array<double, 3>> points{
      {0.0, 0.0, 0.0}, {0.1, -0.2, 0.0}, {1e-300, 3.141592653589793, -0.0}, {-7.5, 1e10, 0.0}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const VtkRealArray pressure{"pressure", 1, {101325.0, -1.0 / 3.0, nan, inf}};
  const VtkRealArray velocity{"velocity", 3, {1, 2, 3, 4, 5, 6, 0.1, 0.2, 0.3, -inf, 0, 5e-324}};
  const VtkIntArray kind{"kind", {0, 1, 2, 3}};
  const VtkIntArray id{"id", {std::numeric_limits<std::int64_t>::min(), -1, 42, std::numeric_limits<std::int64_t>::max()}};
  const fs::path file = dir_ / "frame_000001.vtp";
  write_vtp(file, points, {pressure, velocity}, {kind, id});

  const ParsedVtp vtp = parse_vtp(file);
  EXPECT_NE(vtp.header.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                            "header_type=\"UInt64\">"),
            std::string::npos);
  EXPECT_EQ(vtp.points, 4U);
  EXPECT_EQ(vtp.order, (std::vector<std::string>{"pressure", "velocity", "kind", "id", "Points", "connectivity",
                                                 "offsets"}));

  const ParsedArray& p = vtp.arrays.at("Points");
  EXPECT_EQ(p.type, "Float64");
  EXPECT_EQ(p.components, 3);
  std::vector<double> flat;
  for (const auto& q : points) flat.insert(flat.end(), q.begin(), q.end());
  EXPECT_TRUE(same_bits(p.doubles(), flat));

  EXPECT_EQ(vtp.arrays.at("pressure").type, "Float64");
  EXPECT_EQ(vtp.arrays.at("pressure").components, 1);
  EXPECT_TRUE(same_bits(vtp.arrays.at("pressure").doubles(), pressure.values));
  EXPECT_EQ(vtp.arrays.at("velocity").components, 3);
  EXPECT_TRUE(same_bits(vtp.arrays.at("velocity").doubles(), velocity.values));
  EXPECT_EQ(vtp.arrays.at("kind").type, "Int64");
  EXPECT_EQ(vtp.arrays.at("kind").ints(), kind.values);
  EXPECT_EQ(vtp.arrays.at("id").ints(), id.values);

  // One vertex cell per point, so ParaView shows the points.
  EXPECT_NE(vtp.header.find("NumberOfVerts=\"4\""), std::string::npos);
  EXPECT_EQ(vtp.arrays.at("connectivity").ints(), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(vtp.arrays.at("offsets").ints(), (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_EQ(vtp.arrays.at("connectivity").type, "Int64");

  // Nothing but the frame in the directory: no temporary left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// A surface: the points and polygon cells round-trip, and a bad polygon is refused.
TEST_F(VtkTest, PolygonsRoundTrip) {
  const std::vector<std::array<double, 3>> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};
  const fs::path file = dir_ / "surface.vtp";
  isph::io::write_polygons_vtp(file, points, {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}});
  const ParsedVtp vtp = parse_vtp(file);
  EXPECT_EQ(vtp.points, 5U);
  EXPECT_NE(vtp.header.find("NumberOfVerts=\"0\""), std::string::npos);
  EXPECT_NE(vtp.header.find("NumberOfPolys=\"3\""), std::string::npos);
  EXPECT_NE(vtp.header.find("<Polys>"), std::string::npos);
  EXPECT_EQ(vtp.arrays.at("connectivity").ints(), (std::vector<std::int64_t>{0, 3, 2, 1, 0, 1, 4, 1, 2, 4}));
  EXPECT_EQ(vtp.arrays.at("offsets").ints(), (std::vector<std::int64_t>{4, 7, 10}));
  std::vector<double> flat;
  for (const auto& q : points) flat.insert(flat.end(), q.begin(), q.end());
  EXPECT_TRUE(same_bits(vtp.arrays.at("Points").doubles(), flat));
  EXPECT_THROW(isph::io::write_polygons_vtp(dir_ / "bad.vtp", points, {{0, 1}}), std::invalid_argument);
  EXPECT_THROW(isph::io::write_polygons_vtp(dir_ / "bad.vtp", points, {{0, 1, 5}}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "bad.vtp"));
}

// The extruded annulus: its frame holds 3D points (z across the period), and the inner
// cylinder's surface is written turned to its pose.
TEST_F(VtkTest, ThreeDimensionalFrameAndTurnedSurface) {
  isph::geometry::AnnulusSpec a;
  a.dx = 0.004;
  a.inner_radius = 0.025;
  a.outer_radius = 0.05;
  a.inner_omega = 2.0;
  const auto scene = isph::geometry::extrude(isph::geometry::annulus(a), a.dx, 8 * a.dx);
  isph::SchemeSettingsOf<3> s;
  s.dx = a.dx;
  s.periodic = scene.periodic;
  s.gravity = isph::Vec3::Zero();
  const isph::Simulation<3> sim(scene.particles, scene.bodies, s);
  const fs::path frame = dir_ / "frame.vtp";
  isph::write_frame(frame, sim);
  const ParsedVtp vtp = parse_vtp(frame);
  ASSERT_EQ(vtp.points, scene.particles.size());
  const auto xyz = vtp.arrays.at("Points").doubles();
  double zmin = 1e9, zmax = -1e9;
  for (std::size_t k = 0; k < vtp.points; ++k) {
    zmin = std::min(zmin, xyz[3 * k + 2]);
    zmax = std::max(zmax, xyz[3 * k + 2]);
  }
  EXPECT_EQ(zmin, 0.0);  // the wall rows start at z = 0
  EXPECT_NEAR(zmax, 8 * a.dx - 0.5 * a.dx, 1e-12);
  // The outlines become two bands of quads; the inner one (body 1 turns, but its outline
  // is drawn fixed, body -1, as in 2D) written at t = 0.25 s.
  ASSERT_EQ(scene.surfaces.size(), 2u);
  for (const auto& band : scene.surfaces) {
    EXPECT_EQ(band.points.size(), 2 * band.polygons.size());  // a closed band
    for (const auto& q : band.polygons) EXPECT_EQ(q.size(), 4u);
  }
  const fs::path file = dir_ / "inner.vtp";
  isph::write_surface(file, scene.surfaces[1], scene.bodies, 0.25);
  const ParsedVtp surface = parse_vtp(file);
  EXPECT_EQ(surface.points, scene.surfaces[1].points.size());
  EXPECT_NE(surface.header.find("NumberOfPolys=\"" + std::to_string(scene.surfaces[1].polygons.size()) + "\""),
            std::string::npos);
  // A surface on a turning body is turned: body 1 of the scene at a quarter of a radian.
  isph::geometry::Surface3 on_body = scene.surfaces[1];
  on_body.body = isph::geometry::inner_body;
  isph::write_surface(file, on_body, scene.bodies, 0.125);  // 2 rad/s x 0.125 s
  const auto turned = parse_vtp(file).arrays.at("Points").doubles();
  const isph::Vec3 x0 = on_body.points[0];
  const double c = std::cos(0.25), sn = std::sin(0.25);
  EXPECT_NEAR(turned[0], c * x0.x() - sn * x0.y(), 1e-15);
  EXPECT_NEAR(turned[1], sn * x0.x() + c * x0.y(), 1e-15);
  EXPECT_EQ(turned[2], x0.z());
  on_body.body = 7;
  EXPECT_THROW(isph::write_surface(file, on_body, scene.bodies, 0.0), std::invalid_argument);
}

TEST_F(VtkTest, EmptyFrameIsValid) {
  const fs::path file = dir_ / "empty.vtp";
  write_vtp(file, {}, {{"p", 1, {}}}, {{"kind", {}}});
  const ParsedVtp vtp = parse_vtp(file);
  EXPECT_EQ(vtp.points, 0U);
  EXPECT_TRUE(vtp.arrays.at("p").words.empty());
  EXPECT_TRUE(vtp.arrays.at("Points").words.empty());
}

TEST_F(VtkTest, NamesAreXmlEscaped) {
  const fs::path file = dir_ / "names.vtp";
  write_vtp(file, {{1, 2, 3}}, {{"a<b&\"c\"", 1, {5.0}}}, {});
  const std::string text = read_all(file);
  EXPECT_NE(text.find("Name=\"a&lt;b&amp;&quot;c&quot;\""), std::string::npos);
}

TEST_F(VtkTest, MismatchedSizesThrowAndWriteNothing) {
  const std::vector<std::array<double, 3>> points{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const fs::path file = dir_ / "bad.vtp";
  EXPECT_THROW(write_vtp(file, points, {{"p", 1, {1.0, 2.0}}}, {}), std::invalid_argument);
  EXPECT_THROW(write_vtp(file, points, {{"v", 3, {1.0, 2.0, 3.0}}}, {}), std::invalid_argument);
  EXPECT_THROW(write_vtp(file, points, {{"v", 0, {}}}, {}), std::invalid_argument);
  EXPECT_THROW(write_vtp(file, points, {}, {{"kind", {1, 2, 3, 4}}}), std::invalid_argument);
  EXPECT_THROW(write_vtp(file, points, {{"x", 1, {1, 2, 3}}}, {{"x", {1, 2, 3}}}), std::invalid_argument);
  EXPECT_THROW(write_vtp(file, points, {{"", 1, {1, 2, 3}}}, {}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_NO_THROW(write_vtp(file, points, {{"v", 3, std::vector<double>(9, 1.0)}}, {{"kind", {1, 2, 3}}}));
}

namespace {

/// (timestep, file) of every DataSet in a .pvd, in file order.
std::vector<std::pair<std::string, std::string>> parse_pvd(const fs::path& path) {
  const std::string text = read_all(path);
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("<Collection>"), std::string::npos);
  EXPECT_NE(text.find("</Collection>"), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 11), "</VTKFile>\n");
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex re("<DataSet[^>]*/>");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    out.emplace_back(attribute(it->str(), "timestep"), attribute(it->str(), "file"));
  }
  return out;
}

}  // namespace

TEST_F(VtkTest, PvdListsEntriesInOrderAndIsRewrittenOnEveryAdd) {
  const fs::path pvd = dir_ / "run.pvd";
  PvdSeries series(pvd);
  EXPECT_FALSE(fs::exists(pvd));  // nothing to list yet
  series.add(0.0, "frames/f_0.vtp");
  EXPECT_EQ(parse_pvd(pvd).size(), 1U);
  series.add(0.25, "frames/f_1.vtp");
  series.add(0.5, "frames/f_2.vtp");
  EXPECT_EQ(series.size(), 3U);
  const auto entries = parse_pvd(pvd);
  ASSERT_EQ(entries.size(), 3U);
  EXPECT_EQ(entries[0], (std::pair<std::string, std::string>{"0", "frames/f_0.vtp"}));
  EXPECT_EQ(entries[1], (std::pair<std::string, std::string>{"0.25", "frames/f_1.vtp"}));
  EXPECT_EQ(entries[2], (std::pair<std::string, std::string>{"0.5", "frames/f_2.vtp"}));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // no temporaries
}

TEST_F(VtkTest, PvdRewrittenFrameReplacesItsEntry) {
  const fs::path pvd = dir_ / "run.pvd";
  PvdSeries series(pvd);
  series.add(0.0, "a.vtp");
  series.add(0.1, "b.vtp");
  series.add(0.1, "b.vtp");
  EXPECT_EQ(series.size(), 2U);
  EXPECT_EQ(parse_pvd(pvd).size(), 2U);
}

TEST_F(VtkTest, LoadExistingKeepsEntriesUpToTime) {
  const fs::path pvd = dir_ / "run.pvd";
  const double odd_time = 0.1 + 0.2;  // 0.30000000000000004: must survive the text round trip
  {
    PvdSeries series(pvd);
    series.add(0.0, "f0.vtp");
    series.add(0.1, "f1.vtp");
    series.add(odd_time, "f2 & more.vtp");
    series.add(0.4, "f3.vtp");
  }
  PvdSeries restarted(pvd);
  restarted.load_existing(odd_time);
  EXPECT_EQ(restarted.size(), 3U);
  // The dropped frame no longer appears on disk either.
  auto entries = parse_pvd(pvd);
  ASSERT_EQ(entries.size(), 3U);
  EXPECT_EQ(entries[2].second, "f2 &amp; more.vtp");

  restarted.add(0.35, "f3.vtp");
  entries = parse_pvd(pvd);
  ASSERT_EQ(entries.size(), 4U);
  EXPECT_EQ(entries[0].second, "f0.vtp");
  EXPECT_EQ(entries[1].second, "f1.vtp");
  EXPECT_EQ(entries[2].second, "f2 &amp; more.vtp");
  EXPECT_EQ(entries[3], (std::pair<std::string, std::string>{"0.35", "f3.vtp"}));

  PvdSeries early(pvd);
  early.load_existing(0.05);
  EXPECT_EQ(early.size(), 1U);
  PvdSeries everything(dir_ / "run.pvd");
  everything.load_existing(1e9);
  EXPECT_EQ(everything.size(), 1U);  // early's load rewrote the file with one entry
}

TEST_F(VtkTest, LoadExistingWithoutFileStartsEmpty) {
  const fs::path pvd = dir_ / "absent.pvd";
  PvdSeries series(pvd);
  series.load_existing(10.0);
  EXPECT_EQ(series.size(), 0U);
  EXPECT_FALSE(fs::exists(pvd));
}

TEST_F(VtkTest, LoadExistingRejectsMalformedFile) {
  const fs::path pvd = dir_ / "broken.pvd";
  std::ofstream(pvd) << "<VTKFile type=\"Collection\"><Collection>\n"
                        "<DataSet timestep=\"zero\" file=\"a.vtp\"/>\n</Collection></VTKFile>\n";
  PvdSeries series(pvd);
  EXPECT_THROW(series.load_existing(1.0), isph::OutputError);
}

TEST_F(VtkTest, AddRejectsNonFiniteTime) {
  PvdSeries series(dir_ / "run.pvd");
  EXPECT_THROW(series.add(std::numeric_limits<double>::quiet_NaN(), "x.vtp"), std::invalid_argument);
  EXPECT_EQ(series.size(), 0U);
}
