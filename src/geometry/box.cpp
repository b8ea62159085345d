#include "isph/geometry/box.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace isph::geometry {

namespace {

/// Intervals of a side at close to `spacing`, an even number (at least 2), as the 2D
/// generator takes them (wall_chain.cpp): every other wall particle heads a dummy column.
int even_intervals(Real length, Real spacing) {
  int n = std::max(2, static_cast<int>(std::lround(length / spacing)));
  if (n % 2) ++n;
  return n;
}

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("box_tank: " + field + " " + why);
}

void positive(const char* field, Real v) {
  if (!(v > 0.0) || !std::isfinite(v)) bad(field, "must be positive and finite (got " + std::to_string(v) + ")");
}

/// Lattice rows of a fill along one side: the fill rounded to whole spacings, as
/// lattice_fill() rounds it, refused if that overshoots the box's side.
int fill_rows(const char* field, Real fill, Real side, const char* side_field, Real dx) {
  positive(field, fill);
  if (fill > side * (1.0 + 1e-12)) bad(field, "exceeds the box's " + std::string(side_field));
  const int n = static_cast<int>(std::lround(fill / dx));
  if (n < 1) bad(field, "must hold at least one spacing dx");
  if (n * dx > side * (1.0 + 1e-12))
    bad(field, "rounds to " + std::to_string(n) + " spacings dx, more than the box's " + side_field + " holds");
  return n;
}

}  // namespace

Scene3 box_tank(const BoxTankSpec& s) {
  positive("dx", s.dx);
  positive("width", s.width);
  positive("depth", s.depth);
  positive("height", s.height);
  positive("rho0", s.rho0);
  if (s.dummy_layers < 0) bad("dummy_layers", "must be 0 or more");
  const int fx = fill_rows("fill_width", s.fill_width, s.width, "width", s.dx);
  const int fy = fill_rows("fill_depth", s.fill_depth, s.depth, "depth", s.dx);
  const int fz = fill_rows("fill_height", s.fill_height, s.height, "height", s.dx);

  const Real dx = s.dx;
  const int L = s.dummy_layers;
  const bool py = s.periodic_depth;
  if (py) {
    // The lattice must repeat with the period, and a fluid that does not fill the
    // period would be a row of separate blocks, not a flow extruded across the depth.
    if (std::abs(static_cast<Real>(std::lround(s.depth / dx)) * dx - s.depth) > 1e-9 * s.depth)
      bad("depth", "must be a whole multiple of dx when the depth is periodic");
    if (fy * dx < s.depth * (1.0 - 1e-12)) bad("fill_depth", "must be the whole depth when the depth is periodic");
  }
  const std::array<Real, 3> side{s.width, s.depth, s.height};
  std::array<int, 3> n{};
  std::array<Real, 3> h{};  // wall spacing along each axis, close to dx/2
  for (int d = 0; d < 3; ++d) {
    n[d] = even_intervals(side[d], 0.5 * dx);
    h[d] = side[d] / n[d];
  }

  Scene3 scene;
  scene.bodies = {BodyOf<3>{"tank", {}, {}}};
  auto& P = scene.particles;

  // The faces a grid point (i, j, k) lies on, as outward normals: the floor (k = 0) and
  // the four sides (two with a periodic depth); the top (k = n_z) is open, so its rim
  // belongs to the sides alone.
  auto faces = [&](const std::array<int, 3>& g) {
    std::vector<Vec3> out;
    for (int d = 0; d < (py ? 1 : 2); ++d) {
      if (g[d] == 0) out.push_back(-Vec3::Unit(d));
      if (g[d] == n[d]) out.push_back(Vec3::Unit(d));
    }
    if (g[2] == 0) out.push_back(-Vec3::Unit(2));
    return out;
  };

  // Wall particles: every grid point on the floor or a side, once (edge and corner
  // points are shared by their faces, as a 2D joint is by its two pieces). Massless,
  // as in 2D (wall_chain.hpp explains why).
  struct WallPoint {
    std::array<int, 3> g;
    std::size_t index;
  };
  std::vector<WallPoint> walls;
  // Along a periodic y the grid point j = n_y is the image of j = 0: left out.
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1] - (py ? 1 : 0); ++j)
      for (int i = 0; i <= n[0]; ++i) {
        const std::array<int, 3> g{i, j, k};
        const auto f = faces(g);
        if (f.empty()) continue;
        Vec3 nrm = Vec3::Zero();
        for (const auto& e : f) nrm += e;
        const Vec3 x(i * h[0], j * h[1], k * h[2]);
        walls.push_back({g, P.add(x, Vec3::Zero(), 0.0, s.rho0, Kind::wall, 0, -1, nrm.normalized())});
      }

  // Dummies. A wall point heads dummies if its index is odd along every axis that runs
  // in its faces (those are the fluid lattice's (i + 1/2) dx when the side is a multiple
  // of dx). A face point heads a column along its normal; an edge point the block
  // between its two faces' columns; a corner point the cube between its three. Each
  // dummy is offset by (a_f - 1/2) dx along the normal of each face f, a_f = 1..layers
  // (the 2D corner block, convex corners only: every edge of a box is convex).
  for (const auto& w : walls) {
    const auto f = faces(w.g);
    std::array<bool, 3> across{};  // axes normal to one of the point's faces
    for (const auto& e : f)
      for (int d = 0; d < 3; ++d) across[d] = across[d] || e[d] != 0.0;
    bool heads = true;
    Real volume = 1.0;
    for (int d = 0; d < 3; ++d) {
      if (across[d]) {
        volume *= dx;
      } else {
        heads = heads && (w.g[d] % 2 == 1);
        volume *= 2.0 * h[d];  // the columns stand two wall spacings apart
      }
    }
    if (!heads || L == 0) continue;
    const int nf = static_cast<int>(f.size());
    int blocks = 1;
    for (int q = 0; q < nf; ++q) blocks *= L;
    const Vec3 xw = P.x[w.index];
    for (int b = 0; b < blocks; ++b) {
      Vec3 x = xw;
      for (int q = 0, r = b; q < nf; ++q, r /= L) x += ((r % L + 0.5) * dx) * f[static_cast<std::size_t>(q)];
      P.add(x, Vec3::Zero(), s.rho0 * volume, s.rho0, Kind::dummy, 0, static_cast<std::int32_t>(w.index));
    }
  }

  // Fluid: the cubic lattice (i + 1/2) dx over the fill block, mass rho0 dx^3.
  const Real mf = s.rho0 * dx * dx * dx;
  for (int k = 0; k < fz; ++k)
    for (int j = 0; j < fy; ++j)
      for (int i = 0; i < fx; ++i)
        P.add(Vec3((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx), Vec3::Zero(), mf, s.rho0, Kind::fluid);

  // The tank's surface: the floor and the side walls up to the rim (two of them with a
  // periodic depth), on the box's eight corners.
  Surface3 surface;
  surface.body = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) surface.points.emplace_back(i * s.width, j * s.depth, k * s.height);
  // Corner (i, j, k) is point i + 2 j + 4 k.
  surface.polygons = {{0, 2, 3, 1}, {0, 4, 6, 2}, {1, 3, 7, 5}};  // floor, x = 0, x = width
  if (!py) surface.polygons.insert(surface.polygons.end(), {{0, 1, 5, 4}, {2, 6, 7, 3}});  // y = 0, y = depth
  scene.surfaces = {surface};

  scene.container.lo = Vec3::Zero();
  scene.container.hi = Vec3(s.width, s.depth, std::numeric_limits<Real>::infinity());
  if (py) {
    scene.periodic.axis = {false, true, false};
    scene.periodic.lo = Vec3::Zero();
    scene.periodic.hi = Vec3(0.0, s.depth, 0.0);
  }
  return scene;
}

}  // namespace isph::geometry
