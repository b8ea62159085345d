// The animated GIF writer: a file giflib reads back with the frames, size, delay and colours written.
#include <gif_lib.h>
#include <gtest/gtest.h>

#include "../support/temp_dir.hpp"
#include "isph/render/gif.hpp"

namespace {

class GifTest : public isph::test::TempDirTest {};

isph::io::RgbImage solid(int w, int h, std::array<std::uint8_t, 3> c) {
  isph::io::RgbImage img;
  img.width = w;
  img.height = h;
  for (int i = 0; i < w * h; ++i) img.rgb.insert(img.rgb.end(), c.begin(), c.end());
  return img;
}

}  // namespace

TEST_F(GifTest, FramesReadBackWithTheirColours) {
  isph::io::GifAnimation gif(20, 10, 7);
  const auto mid = isph::io::colormap(0.5);
  const std::array<std::uint8_t, 3> viridis{static_cast<std::uint8_t>(mid[0] * 255), static_cast<std::uint8_t>(mid[1] * 255),
                                            static_cast<std::uint8_t>(mid[2] * 255)};
  gif.add(solid(20, 10, {255, 255, 255}));
  gif.add(solid(20, 10, viridis));
  gif.add(solid(20, 10, {0, 0, 0}));
  EXPECT_EQ(gif.frames(), 3u);
  EXPECT_THROW(gif.add(solid(10, 10, {0, 0, 0})), std::invalid_argument);
  const auto path = dir_ / "a.gif";
  gif.write(path);
  EXPECT_EQ(isph::test::read_all(path).substr(0, 6), "GIF89a");

  int err = 0;
  GifFileType* in = DGifOpenFileName(path.c_str(), &err);
  ASSERT_NE(in, nullptr);
  ASSERT_EQ(DGifSlurp(in), GIF_OK);
  EXPECT_EQ(in->SWidth, 20);
  EXPECT_EQ(in->SHeight, 10);
  ASSERT_EQ(in->ImageCount, 3);
  const ColorMapObject* map = in->SColorMap;
  ASSERT_NE(map, nullptr);
  const std::array<std::array<std::uint8_t, 3>, 3> want{{{255, 255, 255}, viridis, {0, 0, 0}}};
  for (int f = 0; f < 3; ++f) {
    const GifColorType c = map->Colors[in->SavedImages[f].RasterBits[57]];
    EXPECT_NEAR(c.Red, want[f][0], 4) << "frame " << f;
    EXPECT_NEAR(c.Green, want[f][1], 4) << "frame " << f;
    EXPECT_NEAR(c.Blue, want[f][2], 4) << "frame " << f;
    GraphicsControlBlock gcb;
    ASSERT_EQ(DGifSavedExtensionToGCB(in, f, &gcb), GIF_OK);
    EXPECT_EQ(gcb.DelayTime, 7);
  }
  DGifCloseFile(in, &err);
}

TEST(Tile, PanelsGoSideBySideInRows) {
  std::vector<isph::io::RgbImage> panels = {solid(4, 3, {255, 0, 0}), solid(4, 3, {0, 255, 0}), solid(4, 3, {0, 0, 255})};
  const auto t = isph::io::tile(panels, 2);
  EXPECT_EQ(t.width, 8);
  EXPECT_EQ(t.height, 6);
  auto px = [&](int x, int y) {
    const std::size_t k = 3 * (static_cast<std::size_t>(y) * 8 + static_cast<std::size_t>(x));
    return std::array<int, 3>{t.rgb[k], t.rgb[k + 1], t.rgb[k + 2]};
  };
  EXPECT_EQ(px(1, 1), (std::array<int, 3>{255, 0, 0}));
  EXPECT_EQ(px(5, 2), (std::array<int, 3>{0, 255, 0}));
  EXPECT_EQ(px(2, 4), (std::array<int, 3>{0, 0, 255}));
  EXPECT_EQ(px(6, 5), (std::array<int, 3>{255, 255, 255}));  // the empty cell is white
}
