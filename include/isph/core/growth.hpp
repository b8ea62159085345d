#pragma once
// How the large arrays of a step grow. The pair arrays, the neighbour lists and the
// pressure matrix are resized every step to sizes that creep up by a few entries at a
// time; std::vector then doubles its storage, so after the second step up to half of the
// largest arrays of a run is never used (docs/performance.md, "Fourth round").
// resize_discarding grows by one eighth instead.
#include <cstddef>
#include <vector>

namespace isph {

/// Resizes v to n for an array whose contents the caller rewrites: when it must grow,
/// the old storage is given back first (no moment with both) and the new one has n / 8
/// to spare.
template <class T, class A>
void resize_discarding(std::vector<T, A>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T, A>().swap(v);
    v.reserve(n + n / 8);
  }
  v.resize(n);
}

}  // namespace isph
