#include "isph/geometry/scenes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace isph::geometry {

Container::TestAt Container::test_at(Real t) const {
  const bool moving = motion.kind != MotionLaw::Kind::fixed;
  const Real back = moving ? -motion.angle(t) : 0.0;
  return {moving, motion.centre, std::cos(back), std::sin(back), local_test()};
}

bool Container::contains(const Vec2& x, Real t) const { return test_at(t)(x); }

namespace {

void add_walls(Scene& scene, const std::vector<Piece>& chain, bool closed, Real rho0, Real dx, int layers) {
  const auto pts = generate_walls(chain, closed, {dx, layers});
  const std::size_t base = scene.particles.size();
  for (const auto& b : pts) {
    const auto mirror = b.mirror < 0 ? -1 : static_cast<std::int32_t>(base + static_cast<std::size_t>(b.mirror));
    scene.particles.add(b.x, Vec2::Zero(), rho0 * b.volume, rho0, b.is_wall ? Kind::wall : Kind::dummy, b.body,
                        mirror, b.normal);
  }
}

void add_fluid(Scene& scene, const std::vector<FluidPoint>& pts, Real rho0) {
  for (const auto& f : pts) scene.particles.add(f.x, Vec2::Zero(), rho0 * f.volume, rho0, Kind::fluid);
}

std::vector<Vec2> sample(const Piece& p, int n) {
  std::vector<Vec2> out;
  for (int k = 0; k <= n; ++k) out.push_back(p.point(static_cast<Real>(k) / n));
  return out;
}

}  // namespace

Scene revolving_tank(const RevolvingTankSpec& s) {
  if (!(s.tank_depth > 0.0 && s.tank_depth < s.barrel_radius))
    throw std::invalid_argument("revolving_tank: the tank depth must be positive and below the barrel radius");
  Scene scene;
  const Real R = s.barrel_radius, Rb = s.barrel_radius - s.tank_depth;
  const Real th1 = s.start_angle - 0.5 * s.opening_angle, th2 = s.start_angle + 0.5 * s.opening_angle;
  auto e = [](Real th) { return Vec2(std::cos(th), std::sin(th)); };

  MotionLaw turn;
  turn.kind = MotionLaw::Kind::rotation;
  turn.omega = s.omega;
  turn.ramp_time = s.ramp_time;

  Body tank{"tank", turn, {}};
  // The barrel is stationary. Only its arc across the tank's opening touches the fluid,
  // so only that arc carries particles; they move with the tank (the circle maps onto
  // itself) but carry velocity zero (paper section 5.1).
  Body barrel{"barrel", turn, {}};
  barrel.velocity.kind = VelocityLaw::Kind::zero;
  if (s.rotating_frame) {
    // Seen from the turning tank, the tank is at rest and the barrel wall slides
    // with -omega x r.
    tank.position = MotionLaw{};
    barrel.position = MotionLaw{};
    barrel.velocity.kind = VelocityLaw::Kind::rotation;
    barrel.velocity.rotation = turn;
    barrel.velocity.rotation.omega = -s.omega;
  }
  if (s.corner_blend > 0.0) {
    // At the corners the barrel's particles take the tank's velocity (in the turning
    // frame: rest), blended to the barrel's own over corner_blend spacings of arc.
    barrel.velocity.blend.angles = {th1, th2};
    barrel.velocity.blend.width = s.corner_blend * s.dx;
    barrel.velocity.blend.toward = s.rotating_frame ? MotionLaw{} : turn;
  }
  scene.bodies = {tank, barrel};

  // Counter-clockwise around the fluid: barrel arc, side wall at th2 inwards, bottom arc
  // back, side wall at th1 outwards. The tank owns the corners where its side walls
  // meet the barrel (rank 0 beats the barrel's 1).
  const std::vector<Piece> chain = {
      Piece::arc(Vec2::Zero(), R, th1, th2, barrel_body, 1),
      Piece::segment(R * e(th2), Rb * e(th2), tank_body),
      Piece::arc(Vec2::Zero(), Rb, th2, th1, tank_body),
      Piece::segment(Rb * e(th1), R * e(th1), tank_body),
  };
  add_walls(scene, chain, true, s.rho0, s.dx, s.dummy_layers);

  scene.container.kind = Container::Kind::sector;
  scene.container.sector = {Vec2::Zero(), Rb, R, th1, th2};
  scene.container.motion = s.rotating_frame ? MotionLaw{} : turn;
  const Real level = sector_fill_level(scene.container.sector, s.fill_fraction);
  add_fluid(scene, ring_fill(scene.container.sector, s.dx, level), s.rho0);

  // Outlines: the whole barrel circle (fixed) and the tank (moving with it).
  Outline circle;
  circle.closed = true;
  for (int k = 0; k < 360; ++k) circle.points.push_back(R * e(2.0 * pi * k / 360.0));
  Outline tank_line;
  tank_line.body = s.rotating_frame ? -1 : tank_body;
  tank_line.closed = false;  // open across the barrel, which the circle draws
  for (std::size_t c = 1; c < chain.size(); ++c) {
    auto pts = sample(chain[c], chain[c].kind == Piece::Kind::arc ? 60 : 1);
    tank_line.points.insert(tank_line.points.end(), pts.begin(), pts.end());
  }
  scene.outlines = {circle, tank_line};
  const Real m = R + (s.dummy_layers + 1) * s.dx;
  scene.view = {-m, m, -m, m};
  return scene;
}

Scene rectangular_tank(const RectangularTankSpec& s) {
  if (!(s.fill_width <= s.width + 1e-12 && s.fill_height <= s.height + 1e-12))
    throw std::invalid_argument("rectangular_tank: the fluid block must fit in the tank");
  Scene scene;
  scene.bodies = {Body{"tank", MotionLaw{}, {}}};
  // Open top: left wall down, bottom, right wall up (fluid on the left of travel).
  const std::vector<Piece> chain = {
      Piece::segment({0.0, s.height}, {0.0, 0.0}, 0),
      Piece::segment({0.0, 0.0}, {s.width, 0.0}, 0),
      Piece::segment({s.width, 0.0}, {s.width, s.height}, 0),
  };
  add_walls(scene, chain, false, s.rho0, s.dx, s.dummy_layers);
  add_fluid(scene, lattice_fill(Vec2::Zero(), s.fill_width, s.fill_height, s.dx), s.rho0);
  scene.container.kind = Container::Kind::box;
  scene.container.lo = {0.0, 0.0};
  scene.container.hi = {s.width, std::numeric_limits<Real>::infinity()};
  Outline walls;
  walls.points = {{0.0, s.height}, {0.0, 0.0}, {s.width, 0.0}, {s.width, s.height}};
  walls.body = 0;
  scene.outlines = {walls};
  const Real m = (s.dummy_layers + 1) * s.dx;
  scene.view = {-m, s.width + m, -m, s.height + m};
  return scene;
}

namespace {

MotionLaw turning(Real omega, Real ramp_time) {
  MotionLaw m;
  m.kind = MotionLaw::Kind::rotation;
  m.omega = omega;
  m.ramp_time = ramp_time;
  return m;
}

Outline circle_outline(Real r, int body) {
  Outline o;
  o.closed = true;
  o.body = body;
  for (int k = 0; k < 360; ++k) o.points.push_back(r * Vec2(std::cos(2.0 * pi * k / 360.0), std::sin(2.0 * pi * k / 360.0)));
  return o;
}

}  // namespace

Scene circular_container(const CircularContainerSpec& s) {
  if (!(s.radius > 4.0 * s.dx)) throw std::invalid_argument("circular_container: the radius must hold 4 spacings");
  Scene scene;
  scene.bodies = {Body{"container", turning(s.omega, s.ramp_time), {}}};
  // One closed arc, counter-clockwise around the fluid: the joint of the full circle
  // with itself is tangent-continuous, so no corner block is added.
  add_walls(scene, {Piece::arc(Vec2::Zero(), s.radius, 0.0, 2.0 * pi, 0)}, true, s.rho0, s.dx, s.dummy_layers);
  scene.container.kind = Container::Kind::sector;
  scene.container.sector = {Vec2::Zero(), 0.0, s.radius, -pi, pi};
  // Rings at (k + 1/2) dr from the centre, as in the paper's fill (Monaghan 2006).
  add_fluid(scene, ring_fill(scene.container.sector, s.dx, std::numeric_limits<Real>::infinity()), s.rho0);
  scene.outlines = {circle_outline(s.radius, -1)};
  const Real m = s.radius + (s.dummy_layers + 1) * s.dx;
  scene.view = {-m, m, -m, m};
  return scene;
}

Scene annulus(const AnnulusSpec& s) {
  if (!(s.inner_radius > (s.dummy_layers + 1) * s.dx))
    throw std::invalid_argument("annulus: the inner cylinder must hold its dummy layers");
  if (!(s.outer_radius - s.inner_radius > 4.0 * s.dx))
    throw std::invalid_argument("annulus: the gap must hold 4 spacings");
  Scene scene;
  scene.bodies = {Body{"outer", MotionLaw{}, {}}, Body{"inner", turning(s.inner_omega, s.ramp_time), {}}};
  // Fluid on the left of travel: the outer circle counter-clockwise, the inner one
  // clockwise (its outward normal, away from the fluid, points to the centre).
  add_walls(scene, {Piece::arc(Vec2::Zero(), s.outer_radius, 0.0, 2.0 * pi, outer_body)}, true, s.rho0, s.dx,
            s.dummy_layers);
  add_walls(scene, {Piece::arc(Vec2::Zero(), s.inner_radius, 2.0 * pi, 0.0, inner_body)}, true, s.rho0, s.dx,
            s.dummy_layers);
  scene.container.kind = Container::Kind::sector;
  scene.container.sector = {Vec2::Zero(), s.inner_radius, s.outer_radius, -pi, pi};
  add_fluid(scene, ring_fill(scene.container.sector, s.dx, std::numeric_limits<Real>::infinity()), s.rho0);
  scene.outlines = {circle_outline(s.outer_radius, -1), circle_outline(s.inner_radius, -1)};
  const Real m = s.outer_radius + (s.dummy_layers + 1) * s.dx;
  scene.view = {-m, m, -m, m};
  return scene;
}

Scene cavity(const CavitySpec& s) {
  const Real L = s.size, W = s.width > 0.0 ? s.width : s.size;
  if (!(L > 8.0 * s.dx && W > 8.0 * s.dx)) throw std::invalid_argument("cavity: the box must hold 8 spacings");
  Scene scene;
  Body lid{"lid", MotionLaw{}, {}};
  lid.velocity.kind = VelocityLaw::Kind::constant;
  lid.velocity.constant = Vec2(s.lid_speed, 0.0);
  scene.bodies = {Body{"box", MotionLaw{}, {}}, lid};
  // Counter-clockwise: bottom, right, lid (rank 1, so that the fixed walls own the
  // corners and the lid's velocity jump sits between its end particles and the corners),
  // left.
  const std::vector<Piece> chain = {
      Piece::segment({0.0, 0.0}, {W, 0.0}, 0),
      Piece::segment({W, 0.0}, {W, L}, 0),
      Piece::segment({W, L}, {0.0, L}, lid_body, 1),
      Piece::segment({0.0, L}, {0.0, 0.0}, 0),
  };
  add_walls(scene, chain, true, s.rho0, s.dx, s.dummy_layers);
  add_fluid(scene, lattice_fill(Vec2::Zero(), W, L, s.dx), s.rho0);
  scene.container.kind = Container::Kind::box;
  scene.container.lo = {0.0, 0.0};
  scene.container.hi = {W, L};
  Outline walls;
  walls.points = {{0.0, 0.0}, {W, 0.0}, {W, L}, {0.0, L}};
  walls.closed = true;
  scene.outlines = {walls};
  const Real m = (s.dummy_layers + 1) * s.dx;
  scene.view = {-m, W + m, -m, L + m};
  return scene;
}

Scene belt_tank(const BeltTankSpec& s) {
  const Real L = s.length, H = s.wall_height;
  if (!(s.depth > 4.0 * s.dx && L > 4.0 * s.dx)) throw std::invalid_argument("belt_tank: the fluid must hold 4 spacings");
  if (!(H > s.depth)) throw std::invalid_argument("belt_tank: the walls must stand above the fluid");
  Scene scene;
  VelocityLaw slide;
  slide.kind = VelocityLaw::Kind::constant;
  slide.constant = Vec2(s.belt_speed, 0.0);
  scene.bodies = {Body{"end walls", MotionLaw{}, {}}, Body{"belt", MotionLaw{}, slide}};
  // Open top, fluid on the left of travel: left wall down, the belt (rank 1, so that the
  // end walls own the corners), right wall up.
  const std::vector<Piece> chain = {
      Piece::segment({0.0, H}, {0.0, 0.0}, 0),
      Piece::segment({0.0, 0.0}, {L, 0.0}, belt_body, 1),
      Piece::segment({L, 0.0}, {L, H}, 0),
  };
  add_walls(scene, chain, false, s.rho0, s.dx, s.dummy_layers);
  add_fluid(scene, lattice_fill(Vec2::Zero(), L, s.depth, s.dx), s.rho0);
  scene.container.kind = Container::Kind::box;
  scene.container.lo = {0.0, 0.0};
  scene.container.hi = {L, std::numeric_limits<Real>::infinity()};
  Outline walls;  // the belt stays in place, so the outline is fixed in space
  walls.points = {{0.0, H}, {0.0, 0.0}, {L, 0.0}, {L, H}};
  scene.outlines = {walls};
  const Real m = (s.dummy_layers + 1) * s.dx;
  scene.view = {-m, L + m, -m, H + m};
  return scene;
}

Scene periodic_box(const PeriodicBoxSpec& s) {
  if (!(s.width > 4.0 * s.dx && s.height > 4.0 * s.dx))
    throw std::invalid_argument("periodic_box: the box must hold 4 spacings along each side");
  if (s.initial == PeriodicBoxSpec::Initial::taylor_green && std::abs(s.width - s.height) > 1e-9 * s.width)
    throw std::invalid_argument("periodic_box: the Taylor-Green vortex needs a square box");
  Scene scene;
  const Real k = 2.0 * pi / s.width;
  for (const auto& f : lattice_fill(Vec2::Zero(), s.width, s.height, s.dx)) {
    Vec2 v = Vec2::Zero();
    if (s.initial == PeriodicBoxSpec::Initial::taylor_green)
      v = s.velocity * Vec2(std::sin(k * f.x.x()) * std::cos(k * f.x.y()), -std::cos(k * f.x.x()) * std::sin(k * f.x.y()));
    scene.particles.add(f.x, v, s.rho0 * f.volume, s.rho0, Kind::fluid);
  }
  // The container is the period itself: positions are wrapped into [0, W) x [0, H).
  scene.container.kind = Container::Kind::box;
  scene.container.lo = {0.0, 0.0};
  scene.container.hi = {s.width, s.height};
  Outline period;
  period.points = {{0.0, 0.0}, {s.width, 0.0}, {s.width, s.height}, {0.0, s.height}};
  period.closed = true;
  scene.outlines = {period};
  const Real m = s.dx;
  scene.view = {-m, s.width + m, -m, s.height + m};
  return scene;
}

Scene periodic_channel(const PeriodicChannelSpec& s) {
  const auto nx = static_cast<int>(std::lround(s.length / s.dx));
  const auto ny = static_cast<int>(std::lround(s.height / s.dx));
  if (nx < 1 || ny < 1 || std::abs(nx * s.dx - s.length) > 1e-9 * s.length ||
      std::abs(ny * s.dx - s.height) > 1e-9 * s.height)
    throw std::invalid_argument("periodic_channel: length and height must be whole multiples of the spacing");
  Scene scene;
  VelocityLaw slide;
  slide.kind = VelocityLaw::Kind::constant;
  slide.constant = Vec2(s.top_velocity, 0.0);
  scene.bodies = {Body{"lower wall", MotionLaw{}, {}}, Body{"upper wall", MotionLaw{}, slide}};
  // Each wall: wall particles at spacing dx/2 along the whole period (the one at x = length
  // is the one at x = 0), and under every other one, at the fluid lattice's x = (i + 1/2) dx,
  // a column of dummy particles at depths (l - 1/2) dx, as generate_walls() places them.
  for (int body = 0; body < 2; ++body) {
    const Real y = body == 0 ? 0.0 : s.height;
    const Vec2 normal(0.0, body == 0 ? -1.0 : 1.0);  // outward, away from the fluid
    for (int k = 0; k < 2 * nx; ++k) {
      const Vec2 xw(0.5 * s.dx * k, y);
      const auto wall = static_cast<std::int32_t>(
          scene.particles.add(xw, Vec2::Zero(), 0.0, s.rho0, Kind::wall, body, -1, normal));
      if (k % 2 == 0) continue;
      for (int l = 1; l <= s.dummy_layers; ++l)
        scene.particles.add(xw + (l - 0.5) * s.dx * normal, Vec2::Zero(), s.rho0 * s.dx * s.dx, s.rho0, Kind::dummy,
                            body, wall);
    }
  }
  add_fluid(scene, lattice_fill(Vec2::Zero(), s.length, s.height, s.dx), s.rho0);
  scene.container.kind = Container::Kind::box;
  scene.container.lo = {0.0, 0.0};
  scene.container.hi = {s.length, s.height};
  Outline lower, upper;
  lower.points = {{0.0, 0.0}, {s.length, 0.0}};
  upper.points = {{0.0, s.height}, {s.length, s.height}};
  upper.body = 1;
  scene.outlines = {lower, upper};
  const Real m = (s.dummy_layers + 1) * s.dx;
  scene.view = {0.0, s.length, -m, s.height + m};
  return scene;
}

}  // namespace isph::geometry
