#include "isph/render/picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "isph/core/error.hpp"
#include "isph/io/atomic_file.hpp"

namespace isph::io {
namespace {

using Rgb = std::array<double, 3>;

// matplotlib's viridis (CC0, van der Walt & Smith), sampled at 33 equally spaced
// points from its 256-entry table; linear interpolation between them stays
// within 2/255 of the full table.
constexpr std::array<Rgb, 33> viridis_anchors{{
    {0.267004, 0.004874, 0.329415},  // index 0
    {0.277018, 0.050344, 0.375715},  // index 8
    {0.282327, 0.094955, 0.417331},  // index 16
    {0.282884, 0.135920, 0.453427},  // index 24
    {0.278826, 0.175490, 0.483397},  // index 32
    {0.270595, 0.214069, 0.507052},  // index 40
    {0.258965, 0.251537, 0.524736},  // index 48
    {0.244972, 0.287675, 0.537260},  // index 56
    {0.229739, 0.322361, 0.545706},  // index 64
    {0.214298, 0.355619, 0.551184},  // index 72
    {0.199430, 0.387607, 0.554642},  // index 80
    {0.185556, 0.418570, 0.556753},  // index 88
    {0.172719, 0.448791, 0.557885},  // index 96
    {0.160665, 0.478540, 0.558115},  // index 104
    {0.149039, 0.508051, 0.557250},  // index 112
    {0.137770, 0.537492, 0.554906},  // index 120
    {0.127568, 0.566949, 0.550556},  // index 128
    {0.121148, 0.592739, 0.544641},  // index 135
    {0.120081, 0.622161, 0.534946},  // index 143
    {0.130067, 0.651384, 0.521608},  // index 151
    {0.153894, 0.680203, 0.504172},  // index 159
    {0.191090, 0.708366, 0.482284},  // index 167
    {0.239374, 0.735588, 0.455688},  // index 175
    {0.296479, 0.761561, 0.424223},  // index 183
    {0.360741, 0.785964, 0.387814},  // index 191
    {0.430983, 0.808473, 0.346476},  // index 199
    {0.506271, 0.828786, 0.300362},  // index 207
    {0.585678, 0.846661, 0.249897},  // index 215
    {0.668054, 0.861999, 0.196293},  // index 223
    {0.751884, 0.874951, 0.143228},  // index 231
    {0.835270, 0.886029, 0.102646},  // index 239
    {0.916242, 0.896091, 0.100717},  // index 247
    {0.993248, 0.906157, 0.143936},  // index 255
}};

constexpr Rgb nan_colour{1.0, 0.0, 1.0};  // magenta: not in viridis, so a NaN cannot pass for a value
constexpr Rgb grey_colour{0.78, 0.78, 0.78};
constexpr Rgb ring_colour{0.12, 0.12, 0.12};
constexpr Rgb ink{0.0, 0.0, 0.0};
constexpr Rgb arrow_colour{0.05, 0.05, 0.05};

// Cairo's image surfaces address pixels with int and refuse larger sizes.
constexpr int max_image_side = 32767;

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void set_colour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

// ---------------------------------------------------------------------------
// Ticks

/// The smallest of 1, 2, 2.5, 5 times a power of ten that is >= raw: steps whose
/// multiples read as round numbers.
double nice_step(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 2.5, 5.0}) {
    // The tolerance keeps e.g. raw = 0.2 (stored as 0.2000...01) from jumping to 0.25.
    if (m * magnitude >= raw * (1.0 - 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

/// The multiples of `step` within [lo, hi]. Computed from an index rather than by
/// accumulation, so that rounding errors do not add up or stall the loop.
std::vector<double> tick_values(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  if (!(last >= first) || last - first > 1000.0) return ticks;
  for (double k = first; k <= last; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);  // no "-0.00"
  }
  return ticks;
}

/// Labels with just the digits the step needs (0.02 -> "0.04", 0.025 -> "0.075"),
/// switching to exponent notation where fixed notation would be unreadably long.
std::vector<std::string> tick_labels(const std::vector<double>& ticks, double step) {
  const int exponent = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double mantissa = step / std::pow(10.0, exponent);
  const int extra = std::abs(mantissa - 2.5) < 1e-6 ? 1 : 0;
  double largest = 0.0;
  for (const double t : ticks) largest = std::max(largest, std::abs(t));

  std::vector<std::string> labels;
  labels.reserve(ticks.size());
  char buffer[64];
  const bool scientific = largest >= 1e6 || exponent < -4;
  for (const double t : ticks) {
    if (scientific) {
      const int lead = largest > 0.0 ? static_cast<int>(std::floor(std::log10(largest))) : exponent;
      const int digits = std::clamp(lead - exponent + extra, 0, 15);
      std::snprintf(buffer, sizeof buffer, "%.*e", digits, t);
    } else {
      const int digits = std::clamp(-exponent + extra, 0, 15);
      std::snprintf(buffer, sizeof buffer, "%.*f", digits, t);
    }
    labels.emplace_back(buffer);
  }
  return labels;
}

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};

Ticks make_ticks(double lo, double hi, double step) {
  Ticks t;
  t.values = tick_values(lo, hi, step);
  t.labels = tick_labels(t.values, step);
  return t;
}

// ---------------------------------------------------------------------------
// Text

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

double widest(cairo_t* cr, const std::vector<std::string>& labels) {
  double w = 0.0;
  for (const auto& l : labels) w = std::max(w, text_width(cr, l));
  return w;
}

/// Draws `text` with its ink box placed relative to (x, y): halign 0 = left edge,
/// 0.5 = centre, 1 = right edge at x; valign likewise from top (0) to bottom (1).
/// Aligning the ink box rather than the baseline centres digits on tick marks.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, double halign, double valign) {
  if (text.empty()) return;
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - halign * e.width, y - e.y_bearing - valign * e.height);
  cairo_show_text(cr, text.c_str());
}

/// Text rotated a quarter turn counter-clockwise, centred on (x, y).
void draw_vertical_text(cairo_t* cr, const std::string& text, double x, double y) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  draw_text(cr, text, 0.0, 0.0, 0.5, 0.5);
  cairo_restore(cr);
}

// ---------------------------------------------------------------------------
// Layout

/// World to pixel map of the plot area; y grows upwards in the world and
/// downwards in the image.
struct Frame {
  double left = 0, top = 0, width = 0, height = 0;  ///< plot area [px]
  double scale = 1;                                 ///< px per metre
  double xmin = 0, ymax = 0;
  [[nodiscard]] double px(double x) const { return left + (x - xmin) * scale; }
  [[nodiscard]] double py(double y) const { return top + (ymax - y) * scale; }
};

struct Layout {
  double font = 12;
  Frame frame;
  Ticks xticks, yticks, cticks;
  double bar_left = 0, bar_top = 0, bar_width = 0, bar_height = 0;
};

/// Picks a tick step for an axis so that labels keep clear of each other:
/// `needed(step)` is the spacing in pixels the labels of that step need.
template <class Needed>
double axis_step(double range, double px_per_unit, Needed needed) {
  // range / 8 gives five to nine ticks before the spacing check thins them out.
  double step = nice_step(range / 8.0);
  for (int guard = 0; guard < 60 && step * px_per_unit < needed(step); ++guard) step = nice_step(step * 1.0001);
  return step;
}

/// Colour bar ticks: a round step giving five or six labels where one exists,
/// fewer if the bar is too short for them. Steps of 4 are allowed here besides
/// 1, 2, 2.5 and 5, which closes the gap between 4 and 8 labels that the usual
/// steps leave for ranges such as 0.07 to 0.26.
Ticks colour_ticks(double lo, double hi, double bar_height, double font) {
  const double range = hi - lo;
  Ticks best;
  double best_score = std::numeric_limits<double>::infinity();
  const double decade = std::pow(10.0, std::floor(std::log10(range)) - 2.0);
  for (double magnitude = decade; magnitude <= range * 10.0; magnitude *= 10.0) {
    for (const double m : {1.0, 2.0, 2.5, 4.0, 5.0}) {
      const double step = m * magnitude;
      const std::size_t count = tick_values(lo, hi, step).size();
      if (count < 2 || count > 12) continue;
      const bool fits = step / range * bar_height >= 1.6 * font;
      // Prefer 5 or 6 labels; among equals the larger step (fewer digits) wins,
      // hence <= with steps visited in increasing order.
      const double score = std::max(std::abs(static_cast<double>(count) - 5.5) - 0.5, 0.0) + (fits ? 0.0 : 100.0);
      if (score <= best_score) {
        best_score = score;
        best = make_ticks(lo, hi, step);
      }
    }
  }
  if (best.values.size() < 2) {
    // Too narrow a range for two round multiples: label the ends.
    best.values = {lo, hi};
    best.labels = tick_labels(best.values, range);
  }
  return best;
}

Layout make_layout(cairo_t* cr, const PictureSpec& spec, double lo, double hi) {
  Layout L;
  const double w = spec.width_px;
  const double h = spec.height_px;
  L.font = std::clamp(std::min(w, h) / 50.0, 8.0, 28.0);
  const double f = L.font;
  cairo_set_font_size(cr, f);

  // All spacing is in units of the font size so that the layout scales with the
  // image. Below the plot: tick, gap, tick labels, gap, axis label, margin.
  const double xmin = spec.bounds[0], xmax = spec.bounds[1], ymin = spec.bounds[2], ymax = spec.bounds[3];
  const double tick_len = 0.4 * f;
  const double top = spec.title.empty() ? f : 2.4 * f;
  const double bottom = tick_len + 0.4 * f + f + 0.8 * f + f + f;
  const double bar_gap = 1.2 * f, bar_width = 1.2 * f;
  const double label_x = spec.colorbar_label.empty() ? 0.0 : 0.8 * f + f;

  // The margins depend on the widths of the tick labels, which depend on the
  // scale, which depends on the margins: two passes settle it.
  double ylabel_width = 3.0 * f;
  double clabel_width = 3.0 * f;
  for (int pass = 0; pass < 2; ++pass) {
    // Left: margin, axis label, gap, tick labels, gap, tick. Right: gap, colour
    // bar, tick, gap, tick labels, colour bar label, margin.
    const double left = f + f + 0.6 * f + ylabel_width + 0.3 * f + tick_len;
    const double right = bar_gap + bar_width + tick_len + 0.3 * f + clabel_width + label_x + f;
    const double avail_w = std::max(w - left - right, 1.0);
    const double avail_h = std::max(h - top - bottom, 1.0);
    Frame& fr = L.frame;
    fr.scale = std::min(avail_w / (xmax - xmin), avail_h / (ymax - ymin));
    fr.width = (xmax - xmin) * fr.scale;
    fr.height = (ymax - ymin) * fr.scale;
    // Centre plot and colour bar together, so a tall domain does not leave the
    // colour bar stranded at the image edge.
    fr.left = left + 0.5 * (avail_w - fr.width);
    fr.top = top + 0.5 * (avail_h - fr.height);
    fr.xmin = xmin;
    fr.ymax = ymax;

    const double xstep = axis_step(xmax - xmin, fr.scale, [&](double step) {
      return widest(cr, make_ticks(xmin, xmax, step).labels) + 1.2 * f;
    });
    const double ystep = axis_step(ymax - ymin, fr.scale, [&](double) { return 2.0 * f; });
    L.xticks = make_ticks(xmin, xmax, xstep);
    L.yticks = make_ticks(ymin, ymax, ystep);

    // A wide, flat domain would give a very short colour bar; keep it at least half
    // the available height.
    L.bar_height = std::min(std::max(fr.height, 0.5 * avail_h), avail_h);
    L.bar_top = fr.top + 0.5 * (fr.height - L.bar_height);
    L.bar_left = fr.left + fr.width + bar_gap;
    L.bar_width = bar_width;
    L.cticks = colour_ticks(lo, hi, L.bar_height, f);

    ylabel_width = widest(cr, L.yticks.labels);
    clabel_width = widest(cr, L.cticks.labels);
  }
  return L;
}

// ---------------------------------------------------------------------------
// Drawing

void draw_axes(cairo_t* cr, const Layout& L) {
  const Frame& fr = L.frame;
  const double f = L.font;
  const double tick_len = 0.4 * f;
  const double line = std::max(1.0, f / 16.0);
  set_colour(cr, ink);
  cairo_set_line_width(cr, line);
  cairo_rectangle(cr, fr.left, fr.top, fr.width, fr.height);
  cairo_stroke(cr);

  const double bottom = fr.top + fr.height;
  for (std::size_t i = 0; i < L.xticks.values.size(); ++i) {
    const double x = fr.px(L.xticks.values[i]);
    cairo_move_to(cr, x, bottom);
    cairo_line_to(cr, x, bottom + tick_len);
    cairo_stroke(cr);
    draw_text(cr, L.xticks.labels[i], x, bottom + tick_len + 0.4 * f, 0.5, 0.0);
  }
  double widest_y = 0.0;
  for (std::size_t i = 0; i < L.yticks.values.size(); ++i) {
    const double y = fr.py(L.yticks.values[i]);
    cairo_move_to(cr, fr.left, y);
    cairo_line_to(cr, fr.left - tick_len, y);
    cairo_stroke(cr);
    draw_text(cr, L.yticks.labels[i], fr.left - tick_len - 0.3 * f, y, 1.0, 0.5);
    widest_y = std::max(widest_y, text_width(cr, L.yticks.labels[i]));
  }

  draw_text(cr, "x [m]", fr.left + 0.5 * fr.width, bottom + tick_len + 0.4 * f + f + 0.8 * f, 0.5, 0.0);
  draw_vertical_text(cr, "y [m]", fr.left - tick_len - 0.3 * f - widest_y - 0.6 * f - 0.5 * f,
                     fr.top + 0.5 * fr.height);
}

void draw_title(cairo_t* cr, const Layout& L, const std::string& title, double image_width) {
  if (title.empty()) return;
  cairo_save(cr);
  // A title longer than the image is shrunk to fit rather than cut off.
  double size = 1.15 * L.font;
  cairo_set_font_size(cr, size);
  const double room = image_width - 2.0 * L.font;
  if (const double w = text_width(cr, title); w > room && room > 0.0) {
    size *= room / w;
    cairo_set_font_size(cr, size);
  }
  set_colour(cr, ink);
  // Centred over the plot, but moved inwards where that would run off the image.
  const double half = 0.5 * text_width(cr, title);
  const double lowest = L.font + half;
  const double highest = image_width - L.font - half;
  const double over_plot = L.frame.left + 0.5 * L.frame.width;
  const double centre = lowest <= highest ? std::clamp(over_plot, lowest, highest) : 0.5 * image_width;
  draw_text(cr, title, centre, L.frame.top - 0.7 * L.font, 0.5, 1.0);
  cairo_restore(cr);
}

void draw_colour_bar(cairo_t* cr, const Layout& L, double lo, double hi, const std::string& label) {
  const double x = L.bar_left, y = L.bar_top, w = L.bar_width, h = L.bar_height;
  const double f = L.font;
  // A linear gradient with a stop at every anchor reproduces colormap() exactly,
  // since both interpolate linearly between the same anchors.
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0.0, y + h, 0.0, y);
  const double last = static_cast<double>(viridis_anchors.size() - 1);
  for (std::size_t i = 0; i < viridis_anchors.size(); ++i) {
    const Rgb& c = viridis_anchors[i];
    cairo_pattern_add_color_stop_rgb(gradient, static_cast<double>(i) / last, c[0], c[1], c[2]);
  }
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source(cr, gradient);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);

  set_colour(cr, ink);
  cairo_set_line_width(cr, std::max(1.0, f / 16.0));
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);

  const double tick_len = 0.4 * f;
  double widest_label = 0.0;
  for (std::size_t i = 0; i < L.cticks.values.size(); ++i) {
    const double ty = y + h - (L.cticks.values[i] - lo) / (hi - lo) * h;
    cairo_move_to(cr, x + w, ty);
    cairo_line_to(cr, x + w + tick_len, ty);
    cairo_stroke(cr);
    draw_text(cr, L.cticks.labels[i], x + w + tick_len + 0.3 * f, ty, 0.0, 0.5);
    widest_label = std::max(widest_label, text_width(cr, L.cticks.labels[i]));
  }
  draw_vertical_text(cr, label, x + w + tick_len + 0.3 * f + widest_label + 0.8 * f + 0.5 * f, y + 0.5 * h);
}

/// Adds a full circle as its own sub-path, so that many discs fill in one call.
void add_disc(cairo_t* cr, double x, double y, double r) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
}

void draw_particles(cairo_t* cr, const Layout& L, const PictureSpec& spec, double lo, double hi) {
  const Frame& fr = L.frame;
  const double r = std::max(spec.particle_radius * fr.scale, 1.0);
  const auto visible = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && x > fr.left - r && x < fr.left + fr.width + r &&
           y > fr.top - r && y < fr.top + fr.height + r;
  };

  // Particles are gathered into one path per colour (256 levels plus NaN) and
  // filled once each: a call per disc is what makes large pictures slow, and the
  // quantisation is below what the eye can tell apart on a colour map.
  constexpr std::size_t levels = 256;
  constexpr std::size_t nan_level = levels;
  std::vector<std::vector<std::size_t>> by_level(levels + 1);
  std::vector<std::size_t> ringed;
  bool any_grey = false;

  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    const double x = fr.px(spec.points[i][0]);
    const double y = fr.py(spec.points[i][1]);
    if (!visible(x, y)) continue;
    if (spec.marks[i] == Mark::grey) {
      if (!any_grey) cairo_new_path(cr);
      add_disc(cr, x, y, r);  // grey discs are drawn first, so their path is built right away
      any_grey = true;
      continue;
    }
    const double v = spec.values[i];
    std::size_t level = nan_level;
    if (!std::isnan(v)) {
      const double s = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
      level = static_cast<std::size_t>(std::lround(s * static_cast<double>(levels - 1)));
    }
    by_level[level].push_back(i);
    if (spec.marks[i] == Mark::outlined) ringed.push_back(i);
  }
  if (any_grey) {
    set_colour(cr, grey_colour);
    cairo_fill(cr);
  }

  for (std::size_t level = 0; level <= levels; ++level) {
    if (by_level[level].empty()) continue;
    cairo_new_path(cr);
    for (const std::size_t i : by_level[level]) add_disc(cr, fr.px(spec.points[i][0]), fr.py(spec.points[i][1]), r);
    set_colour(cr, level == nan_level ? nan_colour
                                      : colormap(static_cast<double>(level) / static_cast<double>(levels - 1)));
    cairo_fill(cr);
  }

  if (!ringed.empty()) {
    cairo_new_path(cr);
    // The ring sits just inside the disc edge so that it does not make free-surface
    // particles look bigger than the others.
    const double ring = std::clamp(0.25 * r, 0.6, 1.5);
    for (const std::size_t i : ringed) {
      add_disc(cr, fr.px(spec.points[i][0]), fr.py(spec.points[i][1]), std::max(r - 0.5 * ring, 0.5 * r));
    }
    set_colour(cr, ring_colour);
    cairo_set_line_width(cr, ring);
    cairo_stroke(cr);
  }
}

void draw_outlines(cairo_t* cr, const Frame& fr, const std::vector<Polyline>& outlines) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const auto& line : outlines) {
    if (line.points.size() < 2) continue;
    cairo_new_path(cr);
    bool pen_down = false;
    bool broken = false;
    for (const auto& p : line.points) {
      const double x = fr.px(p[0]);
      const double y = fr.py(p[1]);
      // A non-finite vertex lifts the pen instead of sending the line to infinity.
      if (!std::isfinite(x) || !std::isfinite(y)) {
        pen_down = false;
        broken = true;
        continue;
      }
      if (pen_down) {
        cairo_line_to(cr, x, y);
      } else {
        cairo_move_to(cr, x, y);
        pen_down = true;
      }
    }
    if (line.closed && !broken) cairo_close_path(cr);
    cairo_set_source_rgb(cr, line.rgb[0], line.rgb[1], line.rgb[2]);
    cairo_set_line_width(cr, std::max(line.width_px, 0.1));
    cairo_stroke(cr);
  }
}

void draw_arrows(cairo_t* cr, const Layout& L, const std::vector<Arrow>& arrows, double arrow_scale) {
  const Frame& fr = L.frame;
  set_colour(cr, arrow_colour);
  cairo_set_line_width(cr, std::max(1.0, L.font / 14.0));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const auto& a : arrows) {
    const double x0 = fr.px(a.from[0]);
    const double y0 = fr.py(a.from[1]);
    // Pixel y points down, hence the minus on the y component.
    const double dx = a.vector[0] * arrow_scale * fr.scale;
    const double dy = -a.vector[1] * arrow_scale * fr.scale;
    const double length = std::hypot(dx, dy);
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(length) || length < 0.5) continue;
    const double ux = dx / length, uy = dy / length;
    // Head proportional to the arrow, but bounded so that long arrows do not get
    // huge heads and short ones still show a direction.
    const double head = std::min(0.4 * length, std::max(3.0, 0.5 * L.font));
    const double half = 0.45 * head;
    const double bx = x0 + dx - ux * head, by = y0 + dy - uy * head;

    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, bx + ux * 0.2 * head, by + uy * 0.2 * head);
    cairo_stroke(cr);
    cairo_move_to(cr, x0 + dx, y0 + dy);
    cairo_line_to(cr, bx - uy * half, by + ux * half);
    cairo_line_to(cr, bx + uy * half, by - ux * half);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
}

// ---------------------------------------------------------------------------
// Checks and colour range

void check_spec(const PictureSpec& spec) {
  if (spec.width_px < 1 || spec.height_px < 1 || spec.width_px > max_image_side ||
      spec.height_px > max_image_side) {
    throw std::invalid_argument("write_png: image size " + std::to_string(spec.width_px) + "x" +
                                std::to_string(spec.height_px) + " is out of range");
  }
  const auto& b = spec.bounds;
  if (!std::all_of(b.begin(), b.end(), [](double v) { return std::isfinite(v); }) || !(b[1] > b[0]) ||
      !(b[3] > b[2])) {
    throw std::invalid_argument("write_png: bounds must be finite with xmin < xmax and ymin < ymax");
  }
  if (!std::isfinite(spec.vmin) || !std::isfinite(spec.vmax) || spec.vmin > spec.vmax) {
    throw std::invalid_argument("write_png: colour range must be finite with vmin <= vmax");
  }
  if (spec.values.size() != spec.points.size() || spec.marks.size() != spec.points.size()) {
    throw std::invalid_argument("write_png: " + std::to_string(spec.points.size()) + " points but " +
                                std::to_string(spec.values.size()) + " values and " +
                                std::to_string(spec.marks.size()) + " marks");
  }
  if (!std::isfinite(spec.particle_radius) || spec.particle_radius < 0.0 || !std::isfinite(spec.arrow_scale)) {
    throw std::invalid_argument("write_png: particle_radius and arrow_scale must be finite");
  }
}

/// The colour range: as given, or the extent of the finite values of the
/// particles that are coloured, widened where it would be empty.
std::pair<double, double> colour_range(const PictureSpec& spec) {
  double lo = spec.vmin, hi = spec.vmax;
  if (lo == hi) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (std::size_t i = 0; i < spec.values.size(); ++i) {
      const double v = spec.values[i];
      if (spec.marks[i] == Mark::grey || !std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (lo > hi) lo = hi = spec.vmin;  // nothing to take a range from
  }
  // A constant field still needs a range to divide by and to put ticks on; the
  // relative floor keeps ticks representable for large values with tiny spread.
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= magnitude * 1e-9) {
    const double half = magnitude > 0.0 ? 0.1 * magnitude : 0.5;
    const double mid = 0.5 * (lo + hi);
    lo = mid - half;
    hi = mid + half;
  }
  return {lo, hi};
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  // Cairo is C: an exception must not cross it, so report a failed allocation as a status.
  try {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  } catch (...) {
    return CAIRO_STATUS_NO_MEMORY;
  }
}

[[noreturn]] void cairo_failure(const std::filesystem::path& path, cairo_status_t status) {
  throw OutputError("cannot render picture '" + path.string() + "': " + cairo_status_to_string(status));
}

}  // namespace

std::array<double, 3> colormap(double s) {
  if (std::isnan(s)) return nan_colour;
  const double last = static_cast<double>(viridis_anchors.size() - 1);
  const double x = std::clamp(s, 0.0, 1.0) * last;
  const std::size_t k = std::min(static_cast<std::size_t>(x), viridis_anchors.size() - 2);
  const double t = x - static_cast<double>(k);
  const Rgb& a = viridis_anchors[k];
  const Rgb& b = viridis_anchors[k + 1];
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}

namespace {

/// Draws a picture into a fresh image surface.
Surface draw_picture(const PictureSpec& spec, const std::string& what) {
  check_spec(spec);
  const auto [lo, hi] = colour_range(spec);

  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, spec.width_px, spec.height_px));
  if (const cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) cairo_failure(what, s);
  const Context context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  if (const cairo_status_t s = cairo_status(cr); s != CAIRO_STATUS_SUCCESS) cairo_failure(what, s);

  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  const Layout layout = make_layout(cr, spec, lo, hi);

  // Particles, outlines and arrows are clipped to the plot area so that what lies
  // outside the bounds does not paint over the axes and labels.
  cairo_save(cr);
  cairo_rectangle(cr, layout.frame.left, layout.frame.top, layout.frame.width, layout.frame.height);
  cairo_clip(cr);
  draw_particles(cr, layout, spec, lo, hi);
  draw_outlines(cr, layout.frame, spec.outlines);
  draw_arrows(cr, layout, spec.arrows, spec.arrow_scale);
  cairo_restore(cr);

  draw_axes(cr, layout);
  draw_colour_bar(cr, layout, lo, hi, spec.colorbar_label);
  draw_title(cr, layout, spec.title, spec.width_px);

  if (const cairo_status_t s = cairo_status(cr); s != CAIRO_STATUS_SUCCESS) cairo_failure(what, s);
  cairo_surface_flush(surface.get());
  return surface;
}

void write_surface(const std::filesystem::path& path, cairo_surface_t* surface) {
  std::string png;
  if (const cairo_status_t s = cairo_surface_write_to_png_stream(surface, append_to_string, &png);
      s != CAIRO_STATUS_SUCCESS) {
    cairo_failure(path, s);
  }
  write_file_atomic(path, png);
}

}  // namespace

void write_png(const std::filesystem::path& path, const PictureSpec& spec) {
  const Surface surface = draw_picture(spec, path.string());
  write_surface(path, surface.get());
}

RgbImage render(const PictureSpec& spec) {
  const Surface surface = draw_picture(spec, "(in memory)");
  RgbImage img;
  img.width = spec.width_px;
  img.height = spec.height_px;
  img.rgb.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < img.height; ++y) {
    // CAIRO_FORMAT_RGB24 keeps each pixel in a native-endian 32-bit word, 0x00RRGGBB.
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < img.width; ++x) {
      const std::uint32_t px = row[x];
      const std::size_t k = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x));
      img.rgb[k] = static_cast<std::uint8_t>((px >> 16U) & 0xFFU);
      img.rgb[k + 1] = static_cast<std::uint8_t>((px >> 8U) & 0xFFU);
      img.rgb[k + 2] = static_cast<std::uint8_t>(px & 0xFFU);
    }
  }
  return img;
}

RgbImage tile(const std::vector<RgbImage>& panels, int columns) {
  if (panels.empty() || columns < 1) throw std::invalid_argument("tile: no panels or no columns");
  int w = 0, h = 0;
  for (const auto& p : panels) {
    w = std::max(w, p.width);
    h = std::max(h, p.height);
  }
  const int cols = std::min<int>(columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  RgbImage out;
  out.width = w * cols;
  out.height = h * rows;
  out.rgb.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3, 255);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int ox = static_cast<int>(k % static_cast<std::size_t>(cols)) * w;
    const int oy = static_cast<int>(k / static_cast<std::size_t>(cols)) * h;
    const auto& p = panels[k];
    for (int y = 0; y < p.height; ++y) {
      const auto src = p.rgb.begin() + 3 * static_cast<std::ptrdiff_t>(y) * p.width;
      const auto dst = out.rgb.begin() + 3 * ((static_cast<std::ptrdiff_t>(oy) + y) * out.width + ox);
      std::copy(src, src + 3 * p.width, dst);
    }
  }
  return out;
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  if (image.width < 1 || image.height < 1 || image.width > max_image_side || image.height > max_image_side ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw std::invalid_argument("write_png: image size does not match its pixels");
  const Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
  if (const cairo_status_t s = cairo_surface_status(surface.get()); s != CAIRO_STATUS_SUCCESS) cairo_failure(path, s);
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::size_t k = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x));
      row[x] = (static_cast<std::uint32_t>(image.rgb[k]) << 16U) | (static_cast<std::uint32_t>(image.rgb[k + 1]) << 8U) |
               static_cast<std::uint32_t>(image.rgb[k + 2]);
    }
  }
  cairo_surface_mark_dirty(surface.get());
  write_surface(path, surface.get());
}

}  // namespace isph::io
