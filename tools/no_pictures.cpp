// The fuzz build leaves Cairo out; the case reader never draws. This stands in for the
// picture writer so that the runner links, and throws if it is ever reached.
#include <stdexcept>

#include "isph/io/picture.hpp"

namespace isph::io {
void write_png(const std::filesystem::path&, const PictureSpec&) {
  throw std::logic_error("pictures are not built into the fuzz target");
}
std::array<double, 3> colormap(double) { return {0.0, 0.0, 0.0}; }
}  // namespace isph::io
