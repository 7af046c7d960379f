// The pair loop, written once: every stage of every scheme is a gather over CSR neighbour rows.
//
// for_each_particle runs destinations in parallel; for_each_pair folds one destination's row in its
// stored order, the row-wise loops below in an order fixed by the row as well. Each destination's
// sums are therefore formed in the same order whatever the thread count: results are bitwise
// identical with 1 or N threads, and no atomics are needed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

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

// for_each_particle for elementwise updates whose iterations touch only their own index: the loop is
// also declared SIMD, so it vectorises without the compiler having to prove that the property
// columns do not alias.
template <class Body>
void for_each_particle_simd(std::size_t n, Body&& body) {
#pragma omp parallel for simd schedule(static)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) body(static_cast<std::size_t>(i));
}

// The loop of for_each_particle_simd shared out among the threads of an enclosing parallel region,
// without a barrier after it: for several elementwise loops over disjoint columns in one region
// (each region costs a fork and a join; a step has dozens of such loops).
template <class Body>
void simd_loop_nowait(std::size_t n, Body&& body) {
#pragma omp for simd schedule(static) nowait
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
  Pair<D> q;
  for (Offset e = nl.offsets[i]; e < nl.offsets[i + 1]; ++e) {
    q.j = nl.entry(i, e);
    const auto j = static_cast<std::size_t>(q.j);
    for (int a = 0; a < D; ++a) q.xij[a] = box.minimum_image(xi[a] - xs[a][j], a);
    q.r2 = q.xij.squaredNorm();
    q.r = std::sqrt(q.r2);
    f(q);
  }
}

// ---------------------------------------------------------------------------------------------
// Row-wise pair loops (the fast path of the built-in stages).
//
// A stage that wants vectorised arithmetic takes a destination's row in two passes: first every
// entry's terms, in one loop over the row that the compiler turns into SIMD code (gathers of the
// source columns, minimum image by selects, sqrt, kernel, the equation's arithmetic), written to
// per-thread buffers; then the sums, in kRowLanes interleaved partial sums (LaneSums) whose every
// addition is placed by the entry's position in the row alone. Sums are thus the same sequence of
// roundings whatever the vector width or the thread count (they differ from a for_each_pair fold
// of the same row at the round-off level: the order is another one). Buffers are per thread and
// reused: no allocation in a steady state.

// Rows are padded to a whole number of these entries, the padding repeating the row's last
// source, and the sums (LaneSums) take whole blocks. Eight: one 512-bit vector of doubles (two
// 256-bit ones elsewhere). A constant of the source, not of the target, because it fixes the
// order of the sums: every build sums in the same order. The row loops (row_simd) run to a whole
// number of the target's vectors (simd_row_length), so that every entry is computed by the vector
// code and none by the compiler's slower scalar remainder loop.
constexpr std::size_t kRowLanes = 8;

inline std::size_t padded_row_length(std::size_t n) { return (n + kRowLanes - 1) / kRowLanes * kRowLanes; }

// The row loops themselves run over the row rounded up to the target's vector width only: on a
// 256-bit target the entries of a block of eight past that would be computed for nothing (LaneSums
// masks every entry past n, whatever the buffer holds there), a fifth of the row at 26 neighbours.
#if defined(__AVX512F__)
constexpr std::size_t kSimdDoubles = 8;
#elif defined(__AVX__)
constexpr std::size_t kSimdDoubles = 4;
#else
constexpr std::size_t kSimdDoubles = 2;
#endif
static_assert(kRowLanes % kSimdDoubles == 0, "a vector of the target must divide a block of the sums");
inline std::size_t simd_row_length(std::size_t n) { return (n + kSimdDoubles - 1) / kSimdDoubles * kSimdDoubles; }

// A row of a neighbour list as the row-wise loops take it: n entries, their source indices as
// 64-bit integers (with 32-bit ones in the loop GCC takes 16 entries an iteration at 512 bits:
// two vectors of every double, registers spilled, every other row in its remainder loop), padded
// to padded_row_length(n) with copies of the last.
struct PaddedRow {
  const std::int64_t* idx = nullptr;
  std::size_t n = 0;
  std::size_t padded() const { return padded_row_length(n); }
};

// Per-thread scratch: `nfields` arrays of `cap` doubles, and two padded rows.
struct RowScratch {
  std::vector<double> buf;
  std::array<std::vector<std::int64_t>, 2> rows;
  std::size_t cap = 0;
  int nfields = 0;
  // Room for rows of up to n entries and their padding (row_simd writes up to padded_row_length(n)).
  void ensure(std::size_t n, int fields) {
    n = padded_row_length(n);
    if (n <= cap && fields <= nfields) return;
    if (n > cap) cap = std::max<std::size_t>(64, n + n / 2);
    nfields = std::max(fields, nfields);
    buf.assign(cap * static_cast<std::size_t>(nfields), 0.0);
  }
  double* field(int k) { return buf.data() + cap * static_cast<std::size_t>(k); }
  // Row i of nl, padded, in slot 0 or 1 (valid until the slot's next use).
  PaddedRow row_of(const NeighborList& nl, std::size_t i, int slot = 0) {
    const auto n = static_cast<std::size_t>(nl.offsets[i + 1] - nl.offsets[i]);
    if (n == 0) return {};
    const std::size_t np = padded_row_length(n);
    auto& row = rows[static_cast<std::size_t>(slot)];
    if (row.size() < np) row.resize(std::max<std::size_t>(64, np + np / 2));
    std::int64_t* r = row.data();
    nl.decode_row(i, r);
    for (std::size_t t = n; t < np; ++t) r[t] = r[n - 1];
    return {r, n};
  }
};

// A destination's fluid and wall rows (slots 0 and 1 of rs; no wall row without walls) and K
// buffer fields with room for either, as every rate stage takes them.
template <int K>
struct FluidWallRows {
  PaddedRow fluid, wall;
  std::array<double*, K> fields{};
  double* const* F() const { return fields.data(); }
};

template <int K>
inline FluidWallRows<K> fluid_wall_rows(RowScratch& rs, const NeighborList& ff, const NeighborList& fw, bool walls,
                                        std::size_t i) {
  FluidWallRows<K> r;
  r.fluid = rs.row_of(ff, i, 0);
  if (walls) r.wall = rs.row_of(fw, i, 1);
  rs.ensure(std::max(r.fluid.n, r.wall.n), K);
  for (int k = 0; k < K; ++k) r.fields[static_cast<std::size_t>(k)] = rs.field(k);
  return r;
}

// Returned by a call that is not inlined, so that a loop fetches its thread's scratch once.
#if defined(__GNUC__)
__attribute__((noinline))
#endif
inline RowScratch& thread_row_scratch() {
  static thread_local RowScratch s;
  return s;
}

// for_each_particle with the calling thread's row scratch: body(i, scratch). Same static schedule.
template <class Body>
void for_each_particle_rows(std::size_t n, Body&& body) {
#pragma omp parallel
  {
    RowScratch& rs = thread_row_scratch();
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) body(static_cast<std::size_t>(i), rs);
  }
}

namespace detail {
template <int D>
inline unsigned periodic_mask(const Box<D>& box, typename NonDeduced<std::array<double, D>>::type& L) {
  unsigned per = 0;
  for (int a = 0; a < D; ++a) {
    L[a] = box.hi[a] - box.lo[a];
    if (box.periodic[a]) per |= 1u << a;
  }
  return per;
}

// Call f(std::integral_constant<unsigned, PER>{}) for the run-time mask of periodic axes.
template <int D, class F>
inline void with_periodic_mask(unsigned per, F&& f) {
  switch (per) {
    case 0: f(std::integral_constant<unsigned, 0>{}); return;
    case 1: f(std::integral_constant<unsigned, 1>{}); return;
    case 2: f(std::integral_constant<unsigned, 2>{}); return;
    case 3: f(std::integral_constant<unsigned, 3>{}); return;
    default: break;
  }
  if constexpr (D == 3) {
    switch (per) {
      case 4: f(std::integral_constant<unsigned, 4>{}); return;
      case 5: f(std::integral_constant<unsigned, 5>{}); return;
      case 6: f(std::integral_constant<unsigned, 6>{}); return;
      default: f(std::integral_constant<unsigned, 7>{}); return;
    }
  }
}

template <int D, unsigned PER, class E>
inline void row_simd_impl(const std::int64_t* idx, std::size_t n, const Vec<D>& xi, const CCols<D>& xs,
                          const std::array<double, D>& L, const E& e) {
  const double x0 = xi[0], x1 = xi[1], x2 = xi[D - 1];
  const double* s0 = xs[0];
  const double* s1 = xs[1];
  const double* s2 = xs[D - 1];
  const double L0 = L[0], L1 = L[1], L2 = L[D - 1];
#pragma omp simd
  for (std::size_t t = 0; t < n; ++t) {
    const auto j = static_cast<std::size_t>(idx[t]);
    double d0 = x0 - s0[j];
    if constexpr ((PER & 1u) != 0) d0 = Box<D>::minimum_image_periodic(d0, L0);
    double d1 = x1 - s1[j];
    if constexpr ((PER & 2u) != 0) d1 = Box<D>::minimum_image_periodic(d1, L1);
    // Summed as Eigen's squaredNorm does: x^2 + y^2 in 2D, x^2 + (y^2 + z^2) in 3D.
    double r2;
    double d2 = 0.0;
    if constexpr (D == 3) {
      d2 = x2 - s2[j];
      if constexpr ((PER & 4u) != 0) d2 = Box<D>::minimum_image_periodic(d2, L2);
      r2 = d0 * d0 + (d1 * d1 + d2 * d2);
    } else {
      r2 = d0 * d0 + d1 * d1;
    }
    e(t, j, d0, d1, d2, r2, std::sqrt(r2));
  }
  (void)s2;
  (void)x2;
  (void)L2;
}
}  // namespace detail

// Call e(t, j, x, y, z, r^2, r) for every entry t of a padded row (sources at columns xs), with
// x_ij = (x, y, z) (z = 0 in 2D), r^2 and r exactly as for_each_pair computes them, in one loop
// meant to vectorise: e should only compute and store into per-entry buffers at t. e is also
// called for the padding entries n <= t < simd_row_length(n), with the row's last source j, so its
// buffers need that room (RowScratch::ensure gives it); LaneSums leaves their values out. (Scalars
// rather than a small array: GCC does not vectorise a loop with an aggregate in it.)
template <int D, class E>
inline void row_simd(const Box<D>& box, const PaddedRow& r, const Vec<D>& xi, const CCols<D>& xs, const E& e) {
  if (r.n == 0) return;
  std::array<double, D> L{};
  const unsigned per = detail::periodic_mask(box, L);
  detail::with_periodic_mask<D>(per, [&](auto PER) {
    detail::row_simd_impl<D, decltype(PER)::value>(r.idx, simd_row_length(r.n), xi, xs, L, e);
  });
}

// kRowLanes partial sums as a GNU vector (GCC and Clang): elementwise arithmetic, one vector add
// where the target has one.
typedef double RowLanes __attribute__((vector_size(kRowLanes * sizeof(double))));

inline RowLanes load_lanes(const double* v) {
  RowLanes x;
  std::memcpy(&x, v, sizeof x);
  return x;
}

// The partials joined in a fixed tree: pairs of neighbours, then pairs of pairs, ...
inline double join_lanes(const RowLanes& s) {
  static_assert(kRowLanes == 4 || kRowLanes == 8, "join_lanes is written for 4 or 8 partials");
  if constexpr (kRowLanes == 4) {
    return (s[0] + s[1]) + (s[2] + s[3]);
  } else {
    return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
  }
}

// Sums of K fields over the entries of one or more rows, in kRowLanes interleaved partial sums:
// entry t of a row goes to partial t mod kRowLanes, each partial adds its entries in row order,
// and total() joins the partials in a fixed tree. The order of every addition is thus fixed by the
// rows alone (not by the vector width or the thread count), and the additions of a block of
// entries are independent, so they run as one vector add instead of a chain of dependent ones.
typedef std::int64_t RowLanesMask __attribute__((vector_size(kRowLanes * sizeof(std::int64_t))));

template <int K>
struct LaneSums {
  std::array<RowLanes, K> s{};
  // Add entries [0, r.n) of F[0..K) (buffers of r.padded() entries), except those whose source is
  // `skip` (the particle itself in a fluid-fluid row; -1: none). The padding and the skipped entry
  // are masked in registers and add +0: zeroing them in memory first would make the vector loads
  // wait on scalar stores they cannot be forwarded from.
  void add(double* const* F, const PaddedRow& r, std::int64_t skip = -1) {
    RowLanesMask lane;
    for (std::size_t l = 0; l < kRowLanes; ++l) lane[l] = static_cast<std::int64_t>(l);
    const auto n = static_cast<std::int64_t>(r.n);
    for (std::size_t b = 0; b < r.padded(); b += kRowLanes) {
      RowLanesMask id;
      std::memcpy(&id, r.idx + b, sizeof id);
      const RowLanesMask keep = (lane + static_cast<std::int64_t>(b) < n) & (id != skip);
      for (int k = 0; k < K; ++k)
        s[k] += reinterpret_cast<RowLanes>(reinterpret_cast<RowLanesMask>(load_lanes(F[k] + b)) & keep);
    }
  }
  double total(int k) const { return join_lanes(s[k]); }
};

// The sum of v[0..n) in LaneSums' order (as if padded with zeros to whole blocks).
inline double lane_sum(const double* v, std::size_t n) {
  RowLanes s{};
  const std::size_t whole = n / kRowLanes * kRowLanes;
  for (std::size_t b = 0; b < whole; b += kRowLanes) s += load_lanes(v + b);
  RowLanes tail{};
  for (std::size_t t = whole; t < n; ++t) tail[t - whole] = v[t];
  s += tail;
  return join_lanes(s);
}

// Add src[j] over the sources j of a padded row to `sum` (LaneSums' order); buf: r.padded() doubles.
inline void add_gathered(LaneSums<1>& sum, const PaddedRow& r, const double* src, double* buf) {
#pragma omp simd
  for (std::size_t t = 0; t < r.padded(); ++t) buf[t] = src[r.idx[t]];
  sum.add(&buf, r);
}

// The sum over row i of W(r_ij) (LaneSums' order), added to s.
template <int D, class K>
inline double row_kernel_sum(const Box<D>& box, const NeighborList& nl, std::size_t i, const Vec<D>& xi,
                             const CCols<D>& xs, const K& kern, RowScratch& rs, double s) {
  const PaddedRow r = rs.row_of(nl, i);
  rs.ensure(r.n, 1);
  double* w = rs.field(0);
  row_simd(box, r, xi, xs, [&](std::size_t t, std::size_t, double, double, double, double, double rr) EDACSPH_INLINE {
    w[t] = kern.W(rr);
  });
  LaneSums<1> sum;
  sum.add(&w, r);
  return s + sum.total(0);
}

}  // namespace edacsph
