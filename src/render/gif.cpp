#include "isph/render/gif.hpp"

#include <gif_lib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "isph/core/error.hpp"
#include "isph/io/atomic_file.hpp"

namespace isph::io {

namespace {

using Palette = std::vector<std::array<std::uint8_t, 3>>;

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

Palette make_palette() {
  // 208 steps along the colour map (what particles and colour bars are drawn in),
  // 47 greys from black to white (text, axes, outlines, grey boundary particles, the
  // white background) and the magenta that marks NaN.
  Palette p;
  for (int k = 0; k < 208; ++k) {
    const auto c = colormap(static_cast<double>(k) / 207.0);
    p.push_back({to_byte(c[0]), to_byte(c[1]), to_byte(c[2])});
  }
  for (int k = 0; k < 47; ++k) {
    const auto g = static_cast<std::uint8_t>(std::lround(255.0 * k / 46.0));
    p.push_back({g, g, g});
  }
  p.push_back({255, 0, 255});
  return p;
}

int write_to_string(GifFileType* gif, const GifByteType* data, int length) {
  try {
    static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(data), static_cast<std::size_t>(length));
    return length;
  } catch (...) {
    return 0;
  }
}

[[noreturn]] void gif_failure(const std::filesystem::path& path, int error) {
  throw OutputError("cannot encode animation '" + path.string() + "': " + GifErrorString(error));
}

}  // namespace

const Palette& gif_palette() {
  static const Palette palette = make_palette();  // immutable after construction
  return palette;
}

GifAnimation::GifAnimation(int width, int height, int delay_cs)
    : width_(width), height_(height), delay_cs_(delay_cs), lookup_(262144, 0xFF) {
  if (width < 1 || height < 1 || width > 65535 || height > 65535)
    throw std::invalid_argument("GifAnimation: size out of range");
  if (delay_cs < 1 || delay_cs > 65535) throw std::invalid_argument("GifAnimation: delay out of range");
}

void GifAnimation::add(const RgbImage& frame) {
  if (frame.width != width_ || frame.height != height_ ||
      frame.rgb.size() != static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3)
    throw std::invalid_argument("GifAnimation::add: frame of " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + " in an animation of " + std::to_string(width_) + "x" +
                                std::to_string(height_));
  const Palette& pal = gif_palette();
  std::vector<std::uint8_t> idx(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const int r = frame.rgb[3 * i], g = frame.rgb[3 * i + 1], b = frame.rgb[3 * i + 2];
    const std::size_t key = (static_cast<std::size_t>(r >> 2) << 12U) | (static_cast<std::size_t>(g >> 2) << 6U) |
                            static_cast<std::size_t>(b >> 2);
    if (lookup_[key] == 0xFF) {
      // Nearest entry to the middle of the 6-bit cell (within 2 of every colour in it, so
      // white stays white and black black), in plain RGB distance.
      const int cr = ((r >> 2) << 2) + 2, cg = ((g >> 2) << 2) + 2, cb = ((b >> 2) << 2) + 2;
      int best = 0, best_d = 1 << 30;
      for (std::size_t k = 0; k + 1 < pal.size(); ++k) {  // the last entry (magenta) is matched below
        const int d = (cr - pal[k][0]) * (cr - pal[k][0]) + (cg - pal[k][1]) * (cg - pal[k][1]) +
                      (cb - pal[k][2]) * (cb - pal[k][2]);
        if (d < best_d) {
          best_d = d;
          best = static_cast<int>(k);
        }
      }
      const int dm = (cr - 255) * (cr - 255) + cg * cg + (cb - 255) * (cb - 255);
      lookup_[key] = static_cast<std::uint8_t>(dm < best_d ? 255 : best);
    }
    idx[i] = lookup_[key];
  }
  frames_.push_back(std::move(idx));
}

void GifAnimation::write(const std::filesystem::path& path) const {
  if (frames_.empty()) throw std::invalid_argument("GifAnimation::write: no frames");
  std::string bytes;
  int error = 0;
  GifFileType* gif = EGifOpen(&bytes, write_to_string, &error);
  if (gif == nullptr) gif_failure(path, error);
  const Palette& pal = gif_palette();
  std::vector<GifColorType> colours(pal.size());
  for (std::size_t k = 0; k < pal.size(); ++k) colours[k] = {pal[k][0], pal[k][1], pal[k][2]};
  ColorMapObject* map = GifMakeMapObject(256, colours.data());
  auto fail = [&](int err) {
    GifFreeMapObject(map);
    int ignored = 0;
    EGifCloseFile(gif, &ignored);
    gif_failure(path, err);
  };
  if (map == nullptr) fail(E_GIF_ERR_NOT_ENOUGH_MEM);
  EGifSetGifVersion(gif, true);
  if (EGifPutScreenDesc(gif, width_, height_, 8, 255, map) == GIF_ERROR) fail(gif->Error);
  // The NETSCAPE2.0 application block: loop forever.
  const unsigned char app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
  const unsigned char loop[] = {1, 0, 0};
  if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, sizeof app, app) == GIF_ERROR ||
      EGifPutExtensionBlock(gif, sizeof loop, loop) == GIF_ERROR || EGifPutExtensionTrailer(gif) == GIF_ERROR)
    fail(gif->Error);
  for (const auto& f : frames_) {
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = delay_cs_;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_ERROR) fail(gif->Error);
    if (EGifPutImageDesc(gif, 0, 0, width_, height_, false, nullptr) == GIF_ERROR) fail(gif->Error);
    for (int y = 0; y < height_; ++y) {
      // giflib takes a mutable line pointer but does not write through it.
      auto* line = const_cast<GifPixelType*>(f.data() + static_cast<std::ptrdiff_t>(y) * width_);
      if (EGifPutLine(gif, line, width_) == GIF_ERROR) fail(gif->Error);
    }
  }
  GifFreeMapObject(map);
  if (EGifCloseFile(gif, &error) == GIF_ERROR) gif_failure(path, error);
  write_file_atomic(path, bytes);
}

}  // namespace isph::io
