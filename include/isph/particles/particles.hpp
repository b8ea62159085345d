#pragma once
// Particle storage as a structure of arrays.
#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "isph/core/types.hpp"
#include "isph/particles/fields.hpp"

namespace isph {

/// What a particle is. Fluid particles move by the scheme; wall particles sit on a
/// wall line and carry an unknown pressure; dummy particles sit outside the wall and
/// copy the pressure of their wall particle (paper section 5.1).
enum class Kind : std::uint8_t { fluid = 0, wall = 1, dummy = 2 };

inline const char* to_string(Kind k) {
  switch (k) {
    case Kind::fluid: return "fluid";
    case Kind::wall: return "wall";
    case Kind::dummy: return "dummy";
  }
  return "?";
}

/// All particles of a simulation. Boundary particles keep their reference position
/// x0 (at t = 0) so that each body's motion law sets positions as a pure function of
/// time and nothing drifts.
template <int D>
struct Particles {
  std::vector<Vec<D>> x;    ///< position [m]
  std::vector<Vec<D>> v;    ///< velocity [m/s]
  std::vector<Vec<D>> x0;   ///< reference position at t = 0 (boundary particles)
  std::vector<Real> m;      ///< mass [kg] (2D: per unit depth)
  std::vector<Real> rho;    ///< summation density, Eq. 8 [kg/m^3]
  std::vector<Real> p;      ///< pressure [Pa]
  std::vector<Kind> kind;
  std::vector<std::int32_t> body;    ///< body index, -1 for fluid
  std::vector<std::int32_t> mirror;  ///< dummy: the wall particle whose pressure it copies; else -1
  std::vector<std::uint8_t> free_surface;  ///< 1 if on the free surface (p = 0 Dirichlet)
  std::vector<std::int64_t> id;      ///< stable particle id (the index may change: Simulation::reorder_particles)
  std::vector<Vec<D>> n0;   ///< wall particles: unit outward normal at t = 0 (zero otherwise)
  std::vector<Vec<D>> n;    ///< wall particles: the normal now

  /// The registry of the particle set's fields: f(Field, array) for each, in one list.
  /// Adding a per-particle field is its member above and one line here; renumbering
  /// (Simulation::reorder_particles), growth (add) and shrink_to_fit follow it, the frames
  /// write the fields with field_output (io::append_point_data) and the checkpoint holds
  /// those with field_state (io::save_state, io::load_state).
  template <class F>
  void for_each_field(F&& f) {
    each_field(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    each_field(*this, f);
  }

  /// Stored particle indices (mirror) mapped through new_of[old] = new after a renumbering.
  void remap_indices(const std::vector<std::int32_t>& new_of) {
    for (auto& j : mirror)
      if (j >= 0) j = new_of[static_cast<std::size_t>(j)];
  }

  [[nodiscard]] std::size_t size() const { return x.size(); }

  /// Gives back the storage that add()'s growth left unused (up to half of every array).
  void shrink_to_fit() {
    for_each_field([](const char*, auto& a) { a.shrink_to_fit(); });
  }

  /// Appends one particle and returns its index.
  std::size_t add(const Vec<D>& pos, const Vec<D>& vel, Real mass, Real density, Kind k,
                  std::int32_t body_index = -1, std::int32_t mirror_index = -1,
                  const Vec<D>& normal = Vec<D>::Zero()) {
    const std::size_t i = x.size();
    // Every field grows by its zero, then the given values are set.
    for_each_field([](const char*, auto& a) {
      a.push_back(FieldTraits<typename std::decay_t<decltype(a)>::value_type>::zero());
    });
    x[i] = pos;
    v[i] = vel;
    x0[i] = pos;
    m[i] = mass;
    rho[i] = density;
    kind[i] = k;
    body[i] = body_index;
    mirror[i] = mirror_index;
    id[i] = static_cast<std::int64_t>(i);
    n0[i] = normal;
    n[i] = normal;
    return i;
  }

  /// The indices in increasing id: a simulation may renumber its particles
  /// (Simulation::reorder_particles), so outputs that promise one order per particle go by id.
  [[nodiscard]] std::vector<std::size_t> by_id() const {
    std::vector<std::size_t> order(size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (!std::is_sorted(id.begin(), id.end()))
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    return order;
  }

  [[nodiscard]] std::size_t count(Kind k) const {
    std::size_t c = 0;
    for (Kind q : kind) c += (q == k);
    return c;
  }

 private:
  template <class Self, class F>
  static void each_field(Self& s, F& f) {
    // The order of each role is the order of its arrays in the frames and the checkpoint.
    f(Field{"x", field_state}, s.x);  // the frames' points
    f(Field{"v", field_output | field_state, "velocity"}, s.v);
    f(Field{"x0"}, s.x0);
    f(Field{"m"}, s.m);
    f(Field{"p", field_output | field_state, "pressure"}, s.p);
    f(Field{"rho", field_output, "density"}, s.rho);
    f(Field{"kind", field_output}, s.kind);
    f(Field{"body", field_output}, s.body);
    f(Field{"mirror"}, s.mirror);
    f(Field{"free_surface", field_output}, s.free_surface);
    f(Field{"id", field_output | field_state}, s.id);
    f(Field{"n0"}, s.n0);
    f(Field{"n"}, s.n);
  }
};

}  // namespace isph
