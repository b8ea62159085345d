#include "isph/render/picture.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include "../support/temp_dir.hpp"
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "isph/core/error.hpp"

namespace fs = std::filesystem;
using isph::io::colormap;
using isph::io::Mark;
using isph::io::PictureSpec;
using isph::io::write_png;

namespace {

class PictureTest : public isph::test::TempDirTest {};

using isph::test::read_all;

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8U) | static_cast<unsigned char>(s.at(at + i));
  return v;
}

using Rgb8 = std::array<int, 3>;

/// The decoded picture, read back through Cairo's own PNG reader.
class Image {
 public:
  explicit Image(const fs::path& p)
      : surface_(cairo_image_surface_create_from_png(p.c_str()), cairo_surface_destroy) {}
  [[nodiscard]] bool ok() const { return cairo_surface_status(surface_.get()) == CAIRO_STATUS_SUCCESS; }
  [[nodiscard]] int width() const { return cairo_image_surface_get_width(surface_.get()); }
  [[nodiscard]] int height() const { return cairo_image_surface_get_height(surface_.get()); }
  [[nodiscard]] Rgb8 at(int x, int y) const {
    // RGB24 and ARGB32 both store one native-endian 32-bit word per pixel.
    const unsigned char* row = cairo_image_surface_get_data(surface_.get()) +
                               static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(surface_.get());
    std::uint32_t px = 0;
    std::memcpy(&px, row + 4 * x, 4);
    return {static_cast<int>((px >> 16U) & 0xFFU), static_cast<int>((px >> 8U) & 0xFFU),
            static_cast<int>(px & 0xFFU)};
  }
  /// How many pixels lie within `tolerance` (per channel, 0-255) of `c`.
  [[nodiscard]] int count_near(const std::array<double, 3>& c, int tolerance) const {
    int n = 0;
    for (int y = 0; y < height(); ++y) {
      for (int x = 0; x < width(); ++x) {
        if (near(at(x, y), c, tolerance)) ++n;
      }
    }
    return n;
  }
  static bool near(const Rgb8& px, const std::array<double, 3>& c, int tolerance) {
    for (int k = 0; k < 3; ++k) {
      if (std::abs(px[static_cast<std::size_t>(k)] - static_cast<int>(std::lround(c[static_cast<std::size_t>(k)] * 255.0))) >
          tolerance) {
        return false;
      }
    }
    return true;
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

PictureSpec base_spec() {
  PictureSpec spec;
  spec.width_px = 640;
  spec.height_px = 480;
  spec.bounds = {-1.0, 1.0, -1.0, 1.0};
  spec.title = "test";
  spec.colorbar_label = "value [-]";
  spec.vmin = 0.0;
  spec.vmax = 1.0;
  return spec;
}

void add_particle(PictureSpec& spec, double x, double y, double value, Mark mark) {
  spec.points.push_back({x, y});
  spec.values.push_back(value);
  spec.marks.push_back(mark);
}

const std::array<double, 3> magenta{1.0, 0.0, 1.0};

}  // namespace

TEST(Colormap, EndsAndMiddleMatchViridis) {
  const auto check = [](double s, int r, int g, int b) {
    const auto c = colormap(s);
    EXPECT_NEAR(c[0], r / 255.0, 2.0 / 255.0) << "s=" << s;
    EXPECT_NEAR(c[1], g / 255.0, 2.0 / 255.0) << "s=" << s;
    EXPECT_NEAR(c[2], b / 255.0, 2.0 / 255.0) << "s=" << s;
  };
  // s maps to position s * 255 of matplotlib's 256-entry table.
  check(0.0, 0x44, 0x01, 0x54);
  check(1.0, 0xfd, 0xe7, 0x25);
  check(0.5, 0x21, 0x91, 0x8c);   // entry 128
  check(0.25, 0x3b, 0x52, 0x8b);  // entry 64
  check(0.75, 0x5c, 0xc8, 0x63);  // entry 191
}

TEST(Colormap, ClampsOutsideUnitInterval) {
  EXPECT_EQ(colormap(-3.0), colormap(0.0));
  EXPECT_EQ(colormap(7.0), colormap(1.0));
  EXPECT_EQ(colormap(std::numeric_limits<double>::infinity()), colormap(1.0));
}

TEST(Colormap, LightnessIncreasesMonotonically) {
  // Viridis is perceptually ordered: its luminance rises from end to end, which
  // an interpolation or table error would break.
  double previous = -1.0;
  for (int i = 0; i <= 200; ++i) {
    const auto c = colormap(i / 200.0);
    const double luminance = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    EXPECT_GT(luminance, previous) << "s=" << i / 200.0;
    previous = luminance;
  }
}

TEST_F(PictureTest, PngHasSignatureAndRequestedSize) {
  PictureSpec spec = base_spec();
  spec.width_px = 321;
  spec.height_px = 207;
  add_particle(spec, 0.0, 0.0, 0.5, Mark::coloured);
  const fs::path file = dir_ / "size.png";
  write_png(file, spec);

  const std::string png = read_all(file);
  ASSERT_GE(png.size(), 24U);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 321U);
  EXPECT_EQ(be32(png, 20), 207U);

  const Image image(file);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image.width(), 321);
  EXPECT_EQ(image.height(), 207);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // no temporaries
}

TEST_F(PictureTest, LargeParticleHasTopColourAndBackgroundIsWhite) {
  PictureSpec spec = base_spec();
  spec.particle_radius = 0.4;  // about 80 px: the image centre lies well inside it
  add_particle(spec, 0.0, 0.0, 1.0, Mark::coloured);
  const fs::path file = dir_ / "red.png";
  write_png(file, spec);
  const Image image(file);
  ASSERT_TRUE(image.ok());
  EXPECT_TRUE(Image::near(image.at(spec.width_px / 2, spec.height_px / 2), colormap(1.0), 3));
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{spec.width_px - 1, 0}, std::pair{0, spec.height_px - 1},
                             std::pair{spec.width_px - 1, spec.height_px - 1}}) {
    EXPECT_EQ(image.at(x, y), (Rgb8{255, 255, 255})) << x << "," << y;
  }
}

TEST_F(PictureTest, AutoRangeMapsExtremesToEndColoursAndIgnoresNaNAndGrey) {
  PictureSpec spec = base_spec();
  spec.vmin = spec.vmax = 0.0;  // take the range from the values
  spec.particle_radius = 0.2;
  add_particle(spec, -0.5, 0.0, 3.0, Mark::coloured);
  add_particle(spec, 0.5, 0.0, 7.0, Mark::outlined);
  add_particle(spec, 0.0, 0.5, std::numeric_limits<double>::quiet_NaN(), Mark::coloured);
  add_particle(spec, 0.0, -0.5, 1000.0, Mark::grey);  // its value must not stretch the range
  const fs::path file = dir_ / "auto.png";
  write_png(file, spec);
  const Image image(file);
  ASSERT_TRUE(image.ok());
  // A disc of about 40 px radius covers thousands of pixels; the colour bar adds
  // only a thin band of each end colour.
  EXPECT_GT(image.count_near(colormap(0.0), 2), 2000);
  EXPECT_GT(image.count_near(colormap(1.0), 2), 2000);
  EXPECT_GT(image.count_near(magenta, 2), 2000);
  EXPECT_GT(image.count_near({0.78, 0.78, 0.78}, 2), 2000);
}

TEST_F(PictureTest, ColouredParticlesAreDrawnOverGreyOnes) {
  PictureSpec spec = base_spec();
  spec.particle_radius = 0.3;
  add_particle(spec, 0.0, 0.0, 0.0, Mark::coloured);
  add_particle(spec, 0.0, 0.0, 0.0, Mark::grey);  // later in the list, but must stay underneath
  const fs::path file = dir_ / "order.png";
  write_png(file, spec);
  const Image image(file);
  ASSERT_TRUE(image.ok());
  EXPECT_TRUE(Image::near(image.at(spec.width_px / 2, spec.height_px / 2), colormap(0.0), 3));
}

TEST_F(PictureTest, ConstantFieldAndEmptyPictureRender) {
  PictureSpec spec = base_spec();
  spec.vmin = spec.vmax = 2.0;
  for (int i = 0; i < 50; ++i) add_particle(spec, 0.03 * i - 0.75, 0.0, 5.0, Mark::coloured);
  spec.outlines.push_back({{{-0.9, -0.9}, {0.9, -0.9}, {0.9, 0.9}}, true, 2.0, {0.2, 0.2, 0.8}});
  spec.arrows.push_back({{0.0, 0.0}, {1.0, 1.0}});
  spec.arrow_scale = 0.5;
  EXPECT_NO_THROW(write_png(dir_ / "constant.png", spec));
  EXPECT_TRUE(Image(dir_ / "constant.png").ok());

  PictureSpec empty = base_spec();
  empty.title.clear();
  empty.colorbar_label.clear();
  EXPECT_NO_THROW(write_png(dir_ / "empty.png", empty));
  EXPECT_TRUE(Image(dir_ / "empty.png").ok());
}

TEST_F(PictureTest, InvalidSpecsThrowInvalidArgument) {
  PictureSpec spec = base_spec();
  add_particle(spec, 0.0, 0.0, 1.0, Mark::coloured);
  spec.values.push_back(2.0);
  EXPECT_THROW(write_png(dir_ / "a.png", spec), std::invalid_argument);

  spec = base_spec();
  spec.bounds = {1.0, 1.0, 0.0, 1.0};
  EXPECT_THROW(write_png(dir_ / "b.png", spec), std::invalid_argument);

  spec = base_spec();
  spec.width_px = 0;
  EXPECT_THROW(write_png(dir_ / "c.png", spec), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "a.png"));
}

TEST_F(PictureTest, UnwritablePathThrowsOutputError) {
  const fs::path blocker = dir_ / "regular_file";
  std::ofstream(blocker) << "x";
  const fs::path target = blocker / "out.png";
  try {
    write_png(target, base_spec());
    FAIL() << "expected OutputError";
  } catch (const isph::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
}
