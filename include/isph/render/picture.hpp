#pragma once
// PNG pictures of particle fields, drawn with Cairo: particles as discs coloured by a
// value through a perceptual colour map, a colour bar with ticks, axes in metres,
// outlines of the walls, optional velocity arrows.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace isph::io {

using Point2 = std::array<double, 2>;

struct Polyline {
  std::vector<Point2> points;
  bool closed = false;
  double width_px = 2.0;
  std::array<double, 3> rgb{0.0, 0.0, 0.0};
};

/// How a particle is drawn.
enum class Mark : std::uint8_t {
  coloured = 0,   ///< disc filled from the colour map
  outlined = 1,   ///< disc filled from the colour map with a dark ring (free-surface particles)
  grey = 2,       ///< small grey disc (wall and dummy particles)
};

struct Arrow {
  Point2 from;
  Point2 vector;  ///< in world units before `arrow_scale`
};

struct PictureSpec {
  int width_px = 1000;
  int height_px = 900;
  std::array<double, 4> bounds{-1, 1, -1, 1};  ///< xmin, xmax, ymin, ymax of the plotted region [m]; aspect kept 1:1
  std::string title;
  std::string colorbar_label;  ///< e.g. "speed [m/s]"
  double vmin = 0.0, vmax = 1.0;  ///< colour range; if vmin == vmax the range is taken from the values
  double particle_radius = 0.0005;  ///< disc radius in world units [m]
  std::vector<Point2> points;
  std::vector<double> values;  ///< one per point (ignored for Mark::grey)
  std::vector<Mark> marks;     ///< one per point
  std::vector<Polyline> outlines;
  std::vector<Arrow> arrows;
  double arrow_scale = 1.0;  ///< world length per unit of Arrow::vector
};

/// Renders and writes a PNG atomically. Throws isph::OutputError.
void write_png(const std::filesystem::path& path, const PictureSpec& spec);

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Renders a picture into memory (for panels and animation frames).
RgbImage render(const PictureSpec& spec);

/// Panels side by side, `columns` to a row, on white; each cell takes the largest panel's size.
RgbImage tile(const std::vector<RgbImage>& panels, int columns);

/// Writes an image as a PNG atomically. Throws isph::OutputError.
void write_png(const std::filesystem::path& path, const RgbImage& image);

/// The colour map (viridis) at s in [0, 1]; exposed for tests.
std::array<double, 3> colormap(double s);

}  // namespace isph::io
