#include "isph/geometry/wall_chain.hpp"

#include <cmath>
#include <stdexcept>

namespace isph::geometry {

Piece Piece::segment(Vec2 a, Vec2 b, int body, int rank) {
  Piece p;
  p.kind = Kind::segment;
  p.a = a;
  p.b = b;
  p.body = body;
  p.corner_rank = rank;
  return p;
}

Piece Piece::arc(Vec2 centre, Real radius, Real theta_start, Real theta_end, int body, int rank) {
  Piece p;
  p.kind = Kind::arc;
  p.centre = centre;
  p.radius = radius;
  p.theta_start = theta_start;
  p.theta_end = theta_end;
  p.body = body;
  p.corner_rank = rank;
  return p;
}

Real Piece::length() const {
  if (kind == Kind::segment) return (b - a).norm();
  return radius * std::abs(theta_end - theta_start);
}

Vec2 Piece::point(Real s) const {
  if (kind == Kind::segment) return a + s * (b - a);
  const Real th = theta_start + s * (theta_end - theta_start);
  return centre + radius * Vec2(std::cos(th), std::sin(th));
}

Vec2 Piece::tangent(Real s) const {
  if (kind == Kind::segment) return (b - a).normalized();
  const Real th = theta_start + s * (theta_end - theta_start);
  const Real dir = theta_end >= theta_start ? 1.0 : -1.0;
  return dir * Vec2(-std::sin(th), std::cos(th));
}

namespace {

int even_intervals(Real length, Real spacing) {
  int n = std::max(2, static_cast<int>(std::lround(length / spacing)));
  if (n % 2) ++n;
  return n;
}

}  // namespace

std::vector<BoundaryPoint> generate_walls(const std::vector<Piece>& chain, bool closed, const WallSettings& s) {
  if (chain.empty()) return {};
  if (!(s.dx > 0.0) || s.dummy_layers < 0) throw std::invalid_argument("generate_walls: bad settings");
  const Real dx = s.dx;
  const std::size_t np = chain.size();
  std::vector<BoundaryPoint> out;

  // Wall particles of each piece, k = 0..n. At a joint the end of piece i and the start
  // of piece i+1 coincide; one particle stands there, owned by the lower corner_rank.
  std::vector<int> n_int(np);
  std::vector<std::vector<int>> wall_index(np);
  for (std::size_t i = 0; i < np; ++i) n_int[i] = even_intervals(chain[i].length(), 0.5 * dx);
  auto joint_owner = [&](std::size_t i) {  // joint between piece i (end) and piece i+1 (start)
    const std::size_t nxt = (i + 1) % np;
    return chain[i].corner_rank < chain[nxt].corner_rank ? i : nxt;
  };
  for (std::size_t i = 0; i < np; ++i) {
    const Piece& pc = chain[i];
    const int n = n_int[i];
    wall_index[i].assign(static_cast<std::size_t>(n) + 1, -1);
    for (int k = 0; k <= n; ++k) {
      if (k == 0 && (closed || i > 0)) continue;  // the joint, created with the previous piece
      int body = pc.body;
      if (k == n && (closed || i + 1 < np)) body = chain[joint_owner(i)].body;  // a joint
      wall_index[i][k] = static_cast<int>(out.size());
      Vec2 nrm = pc.normal(static_cast<Real>(k) / n);
      if (k == n && (closed || i + 1 < np)) nrm = (nrm + chain[(i + 1) % np].normal(0.0)).normalized();
      out.push_back({pc.point(static_cast<Real>(k) / n), 0.0, true, body, -1, nrm});
    }
  }
  for (std::size_t i = 0; i < np; ++i) {
    if (closed || i > 0) {
      const std::size_t prv = (i + np - 1) % np;
      wall_index[i][0] = wall_index[prv][n_int[prv]];
    }
  }

  // Dummy columns along the outward normal, centred between the even wall particles
  // (k odd), at depths (l - 1/2) dx: the fluid's lattice, or its rings, continued
  // across the wall line.
  for (std::size_t i = 0; i < np; ++i) {
    const Piece& pc = chain[i];
    const int n = n_int[i];
    const Real spacing = pc.length() / n;  // wall spacing; columns are 2 spacings apart
    for (int k = 1; k < n; k += 2) {
      const Real sk = static_cast<Real>(k) / n;
      const int w = wall_index[i][k];
      const Vec2 x = pc.point(sk), nrm = pc.normal(sk);
      for (int l = 1; l <= s.dummy_layers; ++l) {
        const Vec2 xd = x + ((l - 0.5) * dx) * nrm;
        // Along an arc the column spacing scales with the radius of the layer.
        Real along = 2.0 * spacing;
        if (pc.kind == Piece::Kind::arc) along *= (xd - pc.centre).norm() / pc.radius;
        out.push_back({xd, along * dx, false, out[w].body, w, Vec2::Zero()});
      }
    }
  }

  // Convex corners: the quadrant between the two pieces' last columns, on the same
  // lattice, mirrored on the corner wall particle.
  for (std::size_t i = 0; i < np; ++i) {
    if (!closed && i + 1 == np) break;
    const std::size_t nxt = (i + 1) % np;
    const Vec2 t1 = chain[i].tangent(1.0), t2 = chain[nxt].tangent(0.0);
    if (cross2(t1, t2) <= 1e-6) continue;  // straight or concave joint: nothing to fill
    const Vec2 n1 = chain[i].normal(1.0), n2 = chain[nxt].normal(0.0);
    const int w = wall_index[i][n_int[i]];
    const Vec2 c = out[w].x;
    for (int a = 1; a <= s.dummy_layers; ++a)
      for (int b = 1; b <= s.dummy_layers; ++b)
        out.push_back({c + ((a - 0.5) * dx) * n1 + ((b - 0.5) * dx) * n2, dx * dx, false, out[w].body, w, Vec2::Zero()});
  }
  return out;
}

}  // namespace isph::geometry
