#pragma once
// The neighbour stage of a time step: the cell list, the Verlet list, the pair cache of
// the step, and the renumbering of the particles along the cells' space-filling curve.
#include <cstdint>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

template <int D>
class NeighbourSearch {
 public:
  /// The renumbering that puts the particles in the order of a Morton curve over the
  /// cells of the search (CellList::space_filling_order; within a cell the present order
  /// stays): new index k is old index order[k]. nullptr when it is the identity.
  [[nodiscard]] const std::vector<std::int32_t>* renumbering(const std::vector<Vec<D>>& x,
                                                             const SchemeSettingsOf<D>& s);
  /// The particles were renumbered: the Verlet list holds old indices, and the next
  /// search starts it afresh.
  void renumbered();
  /// The neighbour list for the present positions (a cell search, or the Verlet list
  /// filtered to 2h), then the kernel of every pair once (the pair cache) with the
  /// summation density of Eq. 8 into p.rho.
  void update(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const SchemeSettingsOf<D>& s,
              const AnyKernel<D>& kernel);
  /// Drops the neighbour list (until the next update).
  void drop() {
    nl_.offsets.clear();
    nl_.indices.clear();
  }

  [[nodiscard]] const NeighborList& list() const { return nl_; }
  [[nodiscard]] const PairCache<D>& pairs() const { return pc_; }
  /// The cells of the last search (or renumbering); their order numbers the unknowns.
  [[nodiscard]] const CellList<D>& cells() const { return cells_; }
  [[nodiscard]] std::int64_t verlet_builds() const { return verlet_builds_; }
  [[nodiscard]] const std::vector<Vec<D>>& verlet_positions() const { return x_verlet_; }
  void restore_verlet(const std::vector<Vec<D>>& x) {
    x_verlet_ = x;
    verlet_from_saved_ = !x.empty();
  }

 private:
  void find(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const SchemeSettingsOf<D>& s);

  CellList<D> cells_;
  NeighborList nl_;
  // The Verlet list (settings.neighbour_skin > 0): the candidates within 2h + skin and the
  // positions they were found at; nl_ is taken from it each step.
  NeighborList verlet_;
  std::vector<Vec<D>> x_verlet_;
  std::vector<std::int64_t> verlet_keep_;  ///< scratch: pairs kept per particle
  std::int64_t verlet_builds_ = 0;         ///< searches done for the Verlet list
  bool verlet_from_saved_ = false;         ///< build the next list at x_verlet_ (restore_verlet)
  PairCache<D> pc_;  ///< kernel values of the pairs of nl_, at the positions of update()
  std::vector<std::int32_t> order_;  ///< scratch of renumbering()
};

}  // namespace isph
