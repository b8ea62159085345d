#pragma once
// Animated GIF through giflib: frames of the same size, each mapped onto one fixed
// 256-colour palette made for the pictures (viridis, greys, the NaN magenta), so no
// per-frame quantisation is needed and colours stay the same from frame to frame.
#include <filesystem>
#include <string>
#include <vector>

#include "isph/render/picture.hpp"

namespace isph::io {

class GifAnimation {
 public:
  /// delay_cs: time each frame is shown [1/100 s].
  GifAnimation(int width, int height, int delay_cs);
  /// Adds a frame; it must have the animation's size (std::invalid_argument otherwise).
  void add(const RgbImage& frame);
  [[nodiscard]] std::size_t frames() const { return frames_.size(); }
  /// Encodes and writes the file atomically. Throws isph::OutputError.
  void write(const std::filesystem::path& path) const;

 private:
  int width_, height_, delay_cs_;
  std::vector<std::vector<std::uint8_t>> frames_;  ///< palette indices, one byte per pixel
  std::vector<std::uint8_t> lookup_;  ///< nearest palette entry for each 6-6-6-bit colour (0xFF = not yet known)
};

/// The fixed palette, 256 RGB triples (exposed for tests).
const std::vector<std::array<std::uint8_t, 3>>& gif_palette();

}  // namespace isph::io
