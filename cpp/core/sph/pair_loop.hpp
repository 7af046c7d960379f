// The pair loop, written once: every stage of every scheme is a gather over CSR neighbour rows.
//
// for_each_particle runs destinations in parallel; for_each_pair folds one destination's row in its
// stored order. Each destination's sums are therefore formed in the same order whatever the thread
// count: results are bitwise identical with 1 or N threads, and no atomics are needed.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "../box.hpp"
#include "../neighbors.hpp"

namespace edacsph {

template <int D>
struct Pair {
  PIndex j;      // source index
  Vec<D> xij;    // x_i - x_j, minimum image
  double r2, r;  // |x_ij|^2, |x_ij|
};

template <class Body>
void for_each_particle(std::size_t n, Body&& body) {
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) body(static_cast<std::size_t>(i));
}

template <int D>
inline Vec<D> load(const std::array<const double*, D>& cols, std::size_t i) {
  Vec<D> v;
  for (int a = 0; a < D; ++a) v[a] = cols[a][i];
  return v;
}

template <int D>
inline void store(const std::array<double*, D>& cols, std::size_t i, const Vec<D>& v) {
  for (int a = 0; a < D; ++a) cols[a][i] = v[a];
}

// Visit the neighbours of destination i (at xi) in row i of `nl`, sources at columns xs.
template <int D, class F>
inline void for_each_pair(const Box<D>& box, const NeighborList& nl, std::size_t i, const Vec<D>& xi,
                          const CCols<D>& xs, F&& f) {
  const PIndex* p = nl.indices.data() + nl.offsets[i];
  const PIndex* end = nl.indices.data() + nl.offsets[i + 1];
  Pair<D> q;
  for (; p != end; ++p) {
    q.j = *p;
    const auto j = static_cast<std::size_t>(q.j);
    for (int a = 0; a < D; ++a) q.xij[a] = box.minimum_image(xi[a] - xs[a][j], a);
    q.r2 = q.xij.squaredNorm();
    q.r = std::sqrt(q.r2);
    f(q);
  }
}

}  // namespace edacsph
