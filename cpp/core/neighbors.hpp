// Neighbour queries on a CellList: a CSR neighbour list (every j within the radius of each i, for
// the SPH pair loop) and the list of unordered pairs (for users and tests).
//
// Work is split into fixed blocks of particles, independent of the thread count, and each block's
// results are concatenated in block order: the output is identical for any number of threads.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "cell_list.hpp"
#include "parallel.hpp"

namespace edacsph {

// Compressed sparse rows: the neighbours of particle i are indices[offsets[i] .. offsets[i+1]).
//
// A list of an array with itself built with `narrow` (build_neighbor_list_in_place: a System's
// fluid-fluid list, the largest thing a run holds) stores each entry in 16 bits instead: entry e
// of row i is (base[i] + rel[e]) mod n, n the number of rows, and `indices` is empty. The fluid is
// kept sorted by cell, so a row's neighbours lie within a few cells' worth of indices, and modulo
// n also across a periodic axis (the first and the last cells along it are neighbours); a build
// in which some row spans more than 2^16 indices falls back to the wide form. Readers take either
// form through entry() or a row's decoded copy (RowScratch::row_of): the form never shows in a
// result.
struct NeighborList {
  std::vector<Offset> offsets{0};
  std::vector<PIndex> indices;
  std::vector<std::uint16_t> rel;  // the narrow form's entries
  std::vector<PIndex> base;        // the narrow form's row bases
  bool narrow = false;
  std::size_t num_points() const { return offsets.size() - 1; }
  std::size_t num_entries() const { return narrow ? rel.size() : indices.size(); }
  // Entry e (an offset into the entries) of row i.
  PIndex entry(std::size_t i, Offset e) const {
    const auto k = static_cast<std::size_t>(e);
    if (!narrow) return indices[k];
    return decode(base[i], rel[k], static_cast<std::int64_t>(num_points()));
  }
  // Row i's entries, in order, into out[0 .. row length) (any integer type wide enough).
  template <class T>
  void decode_row(std::size_t i, T* out) const {
    const auto b = static_cast<std::size_t>(offsets[i]), e = static_cast<std::size_t>(offsets[i + 1]);
    if (!narrow) {
      for (std::size_t k = b; k < e; ++k) out[k - b] = static_cast<T>(indices[k]);
      return;
    }
    const PIndex bi = base[i];
    const auto n = static_cast<std::int64_t>(num_points());
    for (std::size_t k = b; k < e; ++k) out[k - b] = static_cast<T>(decode(bi, rel[k], n));
  }
  // The wide form of this list (a copy, for inspection).
  NeighborList widened() const {
    if (!narrow) return *this;
    NeighborList w;
    w.offsets = offsets;
    w.indices.resize(rel.size());
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i) decode_row(i, w.indices.data() + offsets[i]);
    return w;
  }

 private:
  // (base + rel) mod n, the row count: base < n and rel < n, so one subtraction at most
  static PIndex decode(PIndex b, std::uint16_t r, std::int64_t n) {
    const std::int64_t j = static_cast<std::int64_t>(b) + r;
    return static_cast<PIndex>(j >= n ? j - n : j);
  }
};

namespace detail {
constexpr std::size_t kBlock = 1024;
// Rows per work unit of the list builders: small enough that a few thousand particles still make
// enough units for every thread, fixed so that the output never depends on the thread count.
constexpr std::size_t kRowBlock = 256;
// Along a periodic axis with at least this many cells, a point and a candidate from a directly
// adjacent (unwrapped) cell are less than 2 cell widths <= 2L/5 apart, so the minimum image is the
// identity for them and can be skipped; only cells on the faces of such an axis apply it.
constexpr std::int64_t kMinCellsNoImage = 5;

struct Segment {
  Offset begin, end;
};

// The 3^D stencil of a cell as runs of contiguous sorted positions (cells adjacent along the last
// axis are adjacent in memory), in exactly the order CellList::for_each_neighbor_cell visits them.
struct Stencil {
  std::array<Segment, 27> seg{};
  int n = 0;
  unsigned image = 0;  // bit a set: axis a needs the minimum image for this cell
};

template <int D>
void make_stencil(const CellList<D>& cells, std::int64_t cell, Stencil& st) {
  const auto& nc = cells.cells_per_axis();
  const Box<D>& box = cells.box();
  const auto& start = cells.cell_start();
  std::array<std::array<std::int64_t, 3>, D> cand{};
  std::array<int, D> count{};
  std::int64_t rest = cell;
  st.n = 0;
  st.image = 0;
  for (int a = D - 1; a >= 0; --a) {
    const std::int64_t c = rest % nc[a];
    rest /= nc[a];
    int m = 0;
    for (int off = -1; off <= 1; ++off) {
      std::int64_t cc = c + off;
      if (box.periodic[a]) {
        cc = (cc + nc[a]) % nc[a];
      } else if (cc < 0 || cc >= nc[a]) {
        continue;
      }
      bool dup = false;
      for (int t = 0; t < m; ++t) dup = dup || cand[a][t] == cc;
      if (!dup) cand[a][m++] = cc;
    }
    count[a] = m;
    if (box.periodic[a] && (nc[a] < kMinCellsNoImage || c == 0 || c == nc[a] - 1)) st.image |= 1u << a;
  }
  auto add_row = [&](std::int64_t base) {
    const auto& cz = cand[D - 1];
    int t = 0;
    while (t < count[D - 1]) {
      int u = t;
      while (u + 1 < count[D - 1] && cz[u + 1] == cz[u] + 1) ++u;
      const Offset b = start[static_cast<std::size_t>(base + cz[t])];
      const Offset e = start[static_cast<std::size_t>(base + cz[u] + 1)];
      if (e > b) st.seg[st.n++] = {b, e};
      t = u + 1;
    }
  };
  if constexpr (D == 2) {
    for (int i = 0; i < count[0]; ++i) add_row(cand[0][i] * nc[1]);
  } else {
    for (int i = 0; i < count[0]; ++i)
      for (int j = 0; j < count[1]; ++j) add_row((cand[0][i] * nc[1] + cand[1][j]) * nc[2]);
  }
}

// Per-thread candidate buffers: the stencil's points copied into one contiguous run (coordinates
// axis by axis, and their particle indices), so that the distance test is one long vector loop.
struct Candidates {
  std::vector<double> x;  // D runs of `cap` values
  std::vector<PIndex> id;
  std::vector<std::int32_t> keep;
  std::vector<double> r2, kept_r2;  // squared distances of every / of the kept candidates (row sums)
  std::vector<PIndex> row;          // one row's entries (build_neighbor_list_in_place)
  std::size_t n = 0, cap = 0;
};
#if defined(__GNUC__)
__attribute__((noinline))
#endif
inline Candidates& thread_candidates() {
  static thread_local Candidates c;
  return c;
}

template <int D>
void gather_candidates(const CellList<D>& cells, const Stencil& st, Candidates& c) {
  std::size_t total = 0;
  for (int s = 0; s < st.n; ++s) total += static_cast<std::size_t>(st.seg[s].end - st.seg[s].begin);
  if (total > c.cap) {
    c.cap = std::max<std::size_t>(total, 2 * c.cap);
    c.x.resize(D * c.cap);
    c.id.resize(c.cap);
    c.keep.resize(c.cap);
    c.r2.resize(c.cap);
    c.kept_r2.resize(c.cap);
    c.row.resize(c.cap);
  }
  // The buffer is per thread and shared by 2D and 3D searches: a 2D search may have grown cap with
  // room for 2 rows only.
  if (c.x.size() < D * c.cap) c.x.resize(D * c.cap);
  const auto& order = cells.order();
  std::size_t o = 0;
  for (int s = 0; s < st.n; ++s) {
    const auto b = static_cast<std::size_t>(st.seg[s].begin), e = static_cast<std::size_t>(st.seg[s].end);
    for (int a = 0; a < D; ++a)
      std::copy(cells.sorted_coords(a) + b, cells.sorted_coords(a) + e, c.x.data() + a * c.cap + o);
    std::copy(order.begin() + static_cast<std::ptrdiff_t>(b), order.begin() + static_cast<std::ptrdiff_t>(e),
              c.id.data() + o);
    o += e - b;
  }
  c.n = total;
}

// out <- the id[t] with keep[t] != 0, in order; returns how many. out must have room for n (entries
// past the returned count may be overwritten).
inline std::size_t compact(const PIndex* id, const std::int32_t* keep, std::size_t n, PIndex* out) {
  std::size_t m = 0, t = 0;
#if defined(__AVX512F__)
  // 16 candidates per step: a mask from the flags, the kept ids packed in a register and stored
  // whole (a compressing store to memory is several times slower on Intel cores); the lanes past
  // the kept ones are overwritten by the next step. m + 16 <= t + 16 <= n: within out's room.
  for (; t + 16 <= n; t += 16) {
    const __m512i k = _mm512_loadu_si512(keep + t);
    const __mmask16 mk = _mm512_test_epi32_mask(k, k);
    _mm512_storeu_si512(out + m, _mm512_maskz_compress_epi32(mk, _mm512_loadu_si512(id + t)));
    m += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mk)));
  }
#endif
  for (; t < n; ++t) {  // branch-free
    out[m] = id[t];
    m += static_cast<std::size_t>(keep[t]);
  }
  return m;
}

// out <- the r2[t] with keep[t] != 0, in order (the companion of compact for the row sums); out
// must have room for n.
inline void compact_r2(const double* r2, const std::int32_t* keep, std::size_t n, double* out) {
  std::size_t m = 0, t = 0;
#if defined(__AVX512F__)
  for (; t + 8 <= n; t += 8) {
    const __m256i k = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(keep + t));
    const __mmask8 mk = _mm512_cmpneq_epi64_mask(_mm512_cvtepi32_epi64(k), _mm512_setzero_si512());
    _mm512_storeu_pd(out + m, _mm512_maskz_compress_pd(mk, _mm512_loadu_pd(r2 + t)));  // as compact
    m += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mk)));
  }
#endif
  for (; t < n; ++t) {  // branch-free
    out[m] = r2[t];
    m += static_cast<std::size_t>(keep[t]);
  }
}

// Append to `out` the indices of the candidates within the radius of xi (strictly), in candidate
// order; with EXCL, also drop the candidate whose index is `self`. Returns how many were kept.
// With R2, their squared distances also go to c.kept_r2, in the same order.
// The distance is computed exactly as CellList::distance2 (minimum image on the axes in IMG), so
// the list is bitwise the one a candidate-by-candidate test gives.
template <int D, unsigned IMG, bool EXCL, bool R2>
std::size_t select_within(Candidates& c, const std::array<double, D>& xi, const std::array<double, D>& L, double r2max,
                          PIndex self, PIndex* out) {
  const std::size_t n = c.n;
  const double* x = c.x.data();
  const PIndex* id = c.id.data();
  std::int32_t* keep = c.keep.data();
  double* r2s = c.r2.data();
  const std::size_t cap = c.cap;
#pragma omp simd
  for (std::size_t t = 0; t < n; ++t) {
    double d = x[t] - xi[0];
    if constexpr ((IMG & 1u) != 0) d = Box<D>::minimum_image_periodic(d, L[0]);
    double r2 = d * d;
    for (int a = 1; a < D; ++a) {
      double e = x[a * cap + t] - xi[a];
      if ((IMG >> a) & 1u) e = Box<D>::minimum_image_periodic(e, L[a]);
      r2 += e * e;
    }
    bool ok = r2 < r2max;
    if constexpr (EXCL) ok = ok && id[t] != self;
    keep[t] = ok ? 1 : 0;
    if constexpr (R2) r2s[t] = r2;
  }
  if constexpr (R2) compact_r2(r2s, keep, n, c.kept_r2.data());
  return compact(id, keep, n, out);
}

template <int D, bool EXCL, bool R2 = false>
std::size_t select_dispatch(unsigned image, Candidates& c, const std::array<double, D>& xi,
                            const std::array<double, D>& L, double r2max, PIndex self, PIndex* out) {
  switch (image) {
    case 0: return select_within<D, 0, EXCL, R2>(c, xi, L, r2max, self, out);
    case 1: return select_within<D, 1, EXCL, R2>(c, xi, L, r2max, self, out);
    case 2: return select_within<D, 2, EXCL, R2>(c, xi, L, r2max, self, out);
    case 3: return select_within<D, 3, EXCL, R2>(c, xi, L, r2max, self, out);
    default: break;
  }
  if constexpr (D == 3) {
    switch (image) {
      case 4: return select_within<D, 4, EXCL, R2>(c, xi, L, r2max, self, out);
      case 5: return select_within<D, 5, EXCL, R2>(c, xi, L, r2max, self, out);
      case 6: return select_within<D, 6, EXCL, R2>(c, xi, L, r2max, self, out);
      default: return select_within<D, 7, EXCL, R2>(c, xi, L, r2max, self, out);
    }
  }
  return 0;
}

// Exclusive use of a cell list's scratch (or of a private one if another build holds it).
template <int D>
class ScratchLease {
 public:
  explicit ScratchLease(const CellList<D>& cells) {
    bool expected = false;
    auto& sc = cells.scratch();
    if (sc.busy.compare_exchange_strong(expected, true)) {
      s_ = &sc;
    } else {
      own_ = std::make_unique<typename CellList<D>::Scratch>();
      s_ = own_.get();
    }
  }
  ~ScratchLease() {
    if (!own_) s_->busy.store(false);
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  typename CellList<D>::Scratch& get() { return *s_; }

 private:
  typename CellList<D>::Scratch* s_ = nullptr;
  std::unique_ptr<typename CellList<D>::Scratch> own_;
};

// Make room for `need` entries in a part; it only ever grows, so a steady state allocates nothing.
inline PIndex* reserve_part(std::vector<PIndex>& part, std::size_t need) {
  if (part.size() < need) part.resize(std::max(need, part.size() + part.size() / 2));
  return part.data();
}

template <int D>
std::array<double, D> box_lengths(const Box<D>& box) {
  std::array<double, D> L{};
  for (int a = 0; a < D; ++a) L[a] = box.hi[a] - box.lo[a];
  return L;
}

// a[0..n) <- its inclusive prefix sums, in parallel: each thread scans one contiguous chunk, then
// adds the total of the chunks before it. Integer sums are exact, so any split gives the same result.
// chunk_total is scratch (kept by the caller, so that a steady state allocates nothing).
inline void inclusive_scan_parallel(Offset* a, std::size_t n, std::vector<Offset>& chunk_total) {
  const auto nn = static_cast<std::int64_t>(n);
#pragma omp parallel
  {
    const int nt = num_threads(), t = thread_num();
#pragma omp single
    chunk_total.assign(static_cast<std::size_t>(nt) + 1, 0);
    const auto [b, e] = thread_share(nn, t, nt);
    Offset run = 0;
    for (std::int64_t i = b; i < e; ++i) a[i] = run += a[i];
    chunk_total[static_cast<std::size_t>(t) + 1] = run;
#pragma omp barrier
#pragma omp single
    for (int k = 0; k < nt; ++k)
      chunk_total[static_cast<std::size_t>(k) + 1] += chunk_total[static_cast<std::size_t>(k)];
    const Offset add = chunk_total[static_cast<std::size_t>(t)];
    if (add != 0)
      for (std::int64_t i = b; i < e; ++i) a[i] += add;
  }
}

}  // namespace detail

namespace detail {
// The rows of the cell-sorted particles k0 .. k1 (one block of a builder), in order: the stencil
// and its candidates gathered once per cell, then for each particle k its row selected into
// dst_for(k, cand), which must have room for cand.n entries, and done(k, i, m, r2, dst) called
// (i = order[k], m entries, r2 their squared distances when kR2, the thread's scratch). Both list builders walk so.
template <int D, bool kR2, class DstFor, class Done>
void walk_block_rows(const CellList<D>& cells, std::size_t k0, std::size_t k1, bool include_self,
                     const std::array<double, D>& L, double r2max, DstFor&& dst_for, Done&& done) {
  const auto& order = cells.order();
  Candidates& cand = thread_candidates();
  Stencil st;
  std::int64_t cur = -1;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::int64_t cell = cells.cell_of_sorted(k);
    if (cell != cur) {
      make_stencil(cells, cell, st);
      gather_candidates(cells, st, cand);
      cur = cell;
    }
    std::array<double, D> xi{};
    for (int a = 0; a < D; ++a) xi[a] = cells.sorted_coords(a)[k];
    PIndex* dst = dst_for(k, cand);
    const std::size_t m = include_self ? select_dispatch<D, false, kR2>(st.image, cand, xi, L, r2max, 0, dst)
                                       : select_dispatch<D, true, kR2>(st.image, cand, xi, L, r2max, order[k], dst);
    done(k, static_cast<std::size_t>(order[k]), m, cand.kept_r2.data(), dst);
  }
}
}  // namespace detail

// Every j with |x_i - x_j| < radius (minimum image), for each particle i in input order; i itself is
// included when include_self. Within a row, neighbours come in cell-stencil order. Rows are found in
// cell-sorted order (neighbouring cells are then close in memory) and scattered to input order.
//
// All particles of a cell share their candidates: the stencil is gathered once per cell into a
// contiguous buffer, and each particle's row is a vectorised distance test over it followed by a
// branch-free compaction. Work buffers live in the cell list's scratch and are reused.
//
// `row_done`, if given, is called as row_done(i, r2, m) for each row as it is found, from the
// thread that found it: i the particle (input order), r2 the squared distances of its m entries in
// row order (a kernel sum over them is then a row sum without a second pass over the list). r2 is
// the thread's own scratch, which row_done may overwrite (e.g. with kernel values, in place).
struct NoRowFn {};

template <int D, class RowFn = NoRowFn>
void build_neighbor_list(const CellList<D>& cells, bool include_self, NeighborList& out, RowFn&& row_done = {}) {
  constexpr bool kR2 = !std::is_same_v<std::decay_t<RowFn>, NoRowFn>;
  const std::size_t n = cells.size();
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kRowBlock - 1) / detail::kRowBlock;
  detail::ScratchLease<D> lease(cells);
  auto& sc = lease.get();
  if (sc.parts.size() < nblocks) sc.parts.resize(nblocks);
  sc.used.assign(nblocks, 0);
  sc.row_start.resize(n + 1);
  const auto& order = cells.order();
  const std::array<double, D> L = detail::box_lengths(cells.box());
  out.offsets.resize(n + 1);
  out.offsets[0] = 0;
  const auto nb = static_cast<std::int64_t>(nblocks);
  // Blocks go to threads by affinity (AffineBlocks: each thread its own contiguous range first),
  // and so does the copy below, over the same ranges, so a thread mostly copies the rows it built,
  // into about the part of the list its share of every later pair loop reads (the fluid is kept in
  // cell order): they stay in its cache. (A dynamic schedule would move each block's buffer
  // between cores from step to step; a static copy would wait for the thread that also runs
  // Python, whose cache holds less of the list.)
  AffineBlocks blocks(nb);
#pragma omp parallel
  blocks.run([&](std::int64_t b) {
    auto& part = sc.parts[static_cast<std::size_t>(b)];
    std::size_t used = 0;
    const std::size_t k0 = static_cast<std::size_t>(b) * detail::kRowBlock, k1 = std::min(n, k0 + detail::kRowBlock);
    detail::walk_block_rows<D, kR2>(
        cells, k0, k1, include_self, L, r2max,
        [&](std::size_t k, const detail::Candidates& cand) {
          sc.row_start[k] = static_cast<Offset>(used);
          return detail::reserve_part(part, used + cand.n) + used;
        },
        [&](std::size_t, std::size_t i, std::size_t m, double* r2, const PIndex*) {
          if constexpr (kR2) row_done(i, r2, m);
          used += m;
        });
    sc.used[static_cast<std::size_t>(b)] = static_cast<Offset>(used);
    // Row lengths in input order (order is a permutation: every entry is written).
    for (std::size_t k = k0; k < k1; ++k) {
      const Offset end = k + 1 < k1 ? sc.row_start[k + 1] : static_cast<Offset>(used);
      out.offsets[static_cast<std::size_t>(order[k]) + 1] = end - sc.row_start[k];
    }
  });
  // Then offsets, then each row copied to its place.
  detail::inclusive_scan_parallel(out.offsets.data() + 1, n, sc.scan_totals);
  out.indices.resize(static_cast<std::size_t>(out.offsets[n]));
  AffineBlocks copies(nb);
#pragma omp parallel
  copies.run([&](std::int64_t b) {
    const std::size_t k0 = static_cast<std::size_t>(b) * detail::kRowBlock, k1 = std::min(n, k0 + detail::kRowBlock);
    const PIndex* part = sc.parts[static_cast<std::size_t>(b)].data();
    for (std::size_t k = k0; k < k1; ++k) {
      const PIndex* src = part + sc.row_start[k];
      const auto i = static_cast<std::size_t>(order[k]);
      const Offset len = out.offsets[i + 1] - out.offsets[i];
      PIndex* dst = out.indices.data() + out.offsets[i];
      for (Offset t = 0; t < len; ++t) dst[t] = src[t];
    }
  });
}

namespace detail {
constexpr PIndex kNarrowSpan = 65535;  // the largest index span a row of the narrow form takes

// The in-place fill of a list of n rows (build_neighbor_list_in_place, build_query_list_in_place):
// slots of len[i] entries, then find_rows(put, over) finds every row, calling put(i, row, m, over)
// with each (copied into its slot if it fits, else `over` set); passes again with the exact
// lengths if some row did not fit; then closes up the slots. With `narrow` the rows are stored in
// the narrow form (NeighborList), or, when some row spans more than kNarrowSpan indices, the pass
// runs again in the wide one. Returns the number of passes.
template <class FindRows>
int fill_in_place(std::size_t n, NeighborList& out, std::vector<PIndex>& len, std::vector<Offset>& scan_totals,
                  FindRows&& find_rows, bool narrow = false) {
  if (len.size() != n) len.assign(n, 0);
  out.offsets.resize(n + 1);
  out.offsets[0] = 0;
  const auto nn = static_cast<std::int64_t>(n);
  int passes = 0;
  // Room for `total` entries in v; the old entries are not needed (every row is written again):
  // freed rather than copied into the new buffer, with room for the margins of the builds that
  // follow.
  auto room = [n](auto& v, std::size_t total) {
    if (total > v.capacity()) {
      std::remove_reference_t<decltype(v)>().swap(v);
      v.reserve(total + total / 16 + 2 * n);
    }
    v.resize(total);
  };
  for (;;) {
    ++passes;
    // slots: offsets[i] is the start of row i's slot of len[i] entries
    Offset* off = out.offsets.data();
    PIndex* cap = len.data();
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nn; ++i) off[i + 1] = cap[i];
    inclusive_scan_parallel(off + 1, n, scan_totals);
    const auto total = static_cast<std::size_t>(off[n]);
    std::atomic<bool> overflow{false};
    out.narrow = narrow;
    if (narrow) {
      std::vector<PIndex>().swap(out.indices);
      room(out.rel, total);
      out.base.resize(n);
      std::uint16_t* rel = out.rel.data();
      PIndex* base = out.base.data();
      std::atomic<bool> far{false};
      // offsets j - i taken modulo n into [-n/2, n - n/2): a row across a periodic axis is as
      // compact as any other
      const std::int64_t nm = nn, half = nn / 2;
      auto put = [off, cap, rel, base, &far, nm, half](std::size_t i, const PIndex* row, std::size_t m, bool& over) {
        if (m <= static_cast<std::size_t>(cap[i])) {
          auto offset = [&](PIndex j) {
            std::int64_t d = static_cast<std::int64_t>(j) - static_cast<std::int64_t>(i);
            if (d < -half) d += nm;
            if (d >= nm - half) d -= nm;
            return d;
          };
          std::uint16_t* dst = rel + off[i];
          // most rows: their least index as the base (two vectorised passes)
          PIndex lo = m > 0 ? row[0] : 0, hi = lo;
          for (std::size_t t = 0; t < m; ++t) {
            lo = std::min(lo, row[t]);
            hi = std::max(hi, row[t]);
          }
          if (hi - lo <= kNarrowSpan) {
            base[i] = lo;
            for (std::size_t t = 0; t < m; ++t) dst[t] = static_cast<std::uint16_t>(row[t] - lo);
          } else {  // a row across a periodic axis: offsets modulo n
            std::int64_t dlo = offset(row[0]), dhi = dlo;
            for (std::size_t t = 1; t < m; ++t) {
              const std::int64_t d = offset(row[t]);
              dlo = std::min(dlo, d);
              dhi = std::max(dhi, d);
            }
            if (dhi - dlo > kNarrowSpan) {
              far.store(true, std::memory_order_relaxed);
            } else {
              std::int64_t b = static_cast<std::int64_t>(i) + dlo;
              if (b < 0) b += nm;
              if (b >= nm) b -= nm;
              base[i] = static_cast<PIndex>(b);
              for (std::size_t t = 0; t < m; ++t) dst[t] = static_cast<std::uint16_t>(offset(row[t]) - dlo);
            }
          }
        } else {
          over = true;
        }
        cap[i] = static_cast<PIndex>(m);
      };
      find_rows(put, overflow);
      if (far.load()) {  // len now holds the exact lengths: the wide pass fits
        narrow = false;
        std::vector<std::uint16_t>().swap(out.rel);
        std::vector<PIndex>().swap(out.base);
        continue;
      }
    } else {
      std::vector<std::uint16_t>().swap(out.rel);
      std::vector<PIndex>().swap(out.base);
      room(out.indices, total);
      PIndex* idx = out.indices.data();
      auto put = [off, cap, idx](std::size_t i, const PIndex* row, std::size_t m, bool& over) {
        if (m <= static_cast<std::size_t>(cap[i]))
          std::copy(row, row + m, idx + off[i]);
        else
          over = true;
        cap[i] = static_cast<PIndex>(m);
      };
      find_rows(put, overflow);
    }
    if (!overflow.load()) break;  // else len holds the exact lengths: the next pass fits
  }
  // Close up the slots: row i moves from its slot start to the sum of the lengths before it, which
  // is never beyond it (each row fits its slot), so a forward pass reads every row before any
  // other row is written over it.
  auto close_up = [&](auto& v) {
    Offset dst = 0;
    auto* e = v.data();
    for (std::size_t i = 0; i < n; ++i) {
      const Offset src = out.offsets[i];
      out.offsets[i] = dst;
      if (src != dst) std::copy(e + src, e + src + len[i], e + dst);
      dst += len[i];
    }
    out.offsets[n] = dst;
    v.resize(static_cast<std::size_t>(dst));
  };
  if (out.narrow)
    close_up(out.rel);
  else
    close_up(out.indices);
  return passes;
}
}  // namespace detail

// The list of build_neighbor_list (the same rows, bitwise), written into `out` without a staging
// copy of its entries: each row i gets a slot of len[i] entries in out.indices (len: the caller's
// expected row lengths, e.g. the last build's with a margin), the rows found in cell-sorted order
// are copied into their slots, and the slots are then closed up, left to right, into the CSR
// layout. Peak memory: the list and its margin, where build_neighbor_list holds the list twice
// (its per-block parts and the list). A row longer than its slot makes the pass run again with
// slots of the exact lengths the pass found (so a first build, len empty, is a counting pass and
// a filling one). On return len holds the row lengths. Returns the number of passes (1 to 3).
// With `narrow` the list is stored in the narrow form where every row allows it (NeighborList).
template <int D, class RowFn = NoRowFn>
int build_neighbor_list_in_place(const CellList<D>& cells, bool include_self, NeighborList& out,
                                 std::vector<PIndex>& len, RowFn&& row_done = {}, bool narrow = false) {
  constexpr bool kR2 = !std::is_same_v<std::decay_t<RowFn>, NoRowFn>;
  const std::size_t n = cells.size();
  const double r2max = cells.radius() * cells.radius();
  const auto nb = static_cast<std::int64_t>((n + detail::kRowBlock - 1) / detail::kRowBlock);
  detail::ScratchLease<D> lease(cells);
  const std::array<double, D> L = detail::box_lengths(cells.box());
  return detail::fill_in_place(
      n, out, len, lease.get().scan_totals,
      [&](auto& put, std::atomic<bool>& overflow) {
        // blocks by affinity, as build_neighbor_list: a thread finds about the rows it later reads
        AffineBlocks blocks(nb);
#pragma omp parallel
        blocks.run([&](std::int64_t b) {
          bool over = false;
          const std::size_t k0 = static_cast<std::size_t>(b) * detail::kRowBlock,
                            k1 = std::min(n, k0 + detail::kRowBlock);
          detail::walk_block_rows<D, kR2>(
              cells, k0, k1, include_self, L, r2max,
              [](std::size_t, detail::Candidates& cand) { return cand.row.data(); },
              [&](std::size_t, std::size_t i, std::size_t m, double* r2, const PIndex* row) {
                if constexpr (kR2) row_done(i, r2, m);
                put(i, row, m, over);
              });
          if (over) overflow.store(true, std::memory_order_relaxed);
        });
      },
      narrow);
}

// For each of n target points (coordinates tgt[a][i]), every binned point of `cells` closer than the
// radius: a list from one particle array to another (fluid -> wall, wall -> fluid).
template <int D>
void build_query_list(const CellList<D>& cells, const CCols<D>& tgt, std::size_t n, NeighborList& out) {
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kRowBlock - 1) / detail::kRowBlock;
  detail::ScratchLease<D> lease(cells);
  auto& sc = lease.get();
  if (sc.parts.size() < nblocks) sc.parts.resize(nblocks);
  sc.used.assign(nblocks, 0);
  out.offsets.resize(n + 1);  // every row's length is written below
  out.offsets[0] = 0;
  const Box<D>& box = cells.box();
  const std::array<double, D> L = detail::box_lengths(box);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    auto& part = sc.parts[static_cast<std::size_t>(b)];
    detail::Candidates& cand = detail::thread_candidates();
    detail::Stencil st;
    std::int64_t cur = -1;
    std::size_t used = 0;
    const std::size_t i0 = static_cast<std::size_t>(b) * detail::kRowBlock, i1 = std::min(n, i0 + detail::kRowBlock);
    for (std::size_t i = i0; i < i1; ++i) {
      Vec<D> x;
      std::array<double, D> xi{};
      for (int a = 0; a < D; ++a) xi[a] = x[a] = box.periodic[a] ? box.wrap(tgt[a][i], a) : tgt[a][i];
      if (cells.beyond_reach(xi)) {  // an empty row (walls far from the fluid), without a search
        out.offsets[i + 1] = 0;
        continue;
      }
      const std::int64_t cell = cells.cell_of_point(x);
      if (cell != cur) {
        detail::make_stencil(cells, cell, st);
        detail::gather_candidates(cells, st, cand);
        cur = cell;
      }
      PIndex* dst = detail::reserve_part(part, used + cand.n) + used;
      const std::size_t m = detail::select_dispatch<D, false>(st.image, cand, xi, L, r2max, 0, dst);
      used += m;
      out.offsets[i + 1] = static_cast<Offset>(m);
    }
    sc.used[static_cast<std::size_t>(b)] = static_cast<Offset>(used);
  }
  detail::inclusive_scan_parallel(out.offsets.data() + 1, n, sc.scan_totals);
  out.indices.resize(static_cast<std::size_t>(out.offsets[n]));
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    const auto bb = static_cast<std::size_t>(b);
    const PIndex* src = sc.parts[bb].data();
    std::copy(src, src + sc.used[bb], out.indices.data() + out.offsets[bb * detail::kRowBlock]);
  }
}

// The list of build_query_list (the same rows, bitwise) written in place, as
// build_neighbor_list_in_place: len holds the expected row lengths (slots), then the row lengths.
template <int D>
int build_query_list_in_place(const CellList<D>& cells, const CCols<D>& tgt, std::size_t n, NeighborList& out,
                              std::vector<PIndex>& len) {
  const double r2max = cells.radius() * cells.radius();
  const auto nb = static_cast<std::int64_t>((n + detail::kRowBlock - 1) / detail::kRowBlock);
  detail::ScratchLease<D> lease(cells);
  const Box<D>& box = cells.box();
  const std::array<double, D> L = detail::box_lengths(box);
  return detail::fill_in_place(n, out, len, lease.get().scan_totals, [&](auto& put, std::atomic<bool>& overflow) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < nb; ++b) {
      detail::Candidates& cand = detail::thread_candidates();
      detail::Stencil st;
      std::int64_t cur = -1;
      bool over = false;
      const std::size_t i0 = static_cast<std::size_t>(b) * detail::kRowBlock, i1 = std::min(n, i0 + detail::kRowBlock);
      for (std::size_t i = i0; i < i1; ++i) {
        Vec<D> x;
        std::array<double, D> xi{};
        for (int a = 0; a < D; ++a) xi[a] = x[a] = box.periodic[a] ? box.wrap(tgt[a][i], a) : tgt[a][i];
        if (cells.beyond_reach(xi)) {  // an empty row (walls far from the fluid), without a search
          put(i, nullptr, 0, over);
          continue;
        }
        const std::int64_t cell = cells.cell_of_point(x);
        if (cell != cur) {
          detail::make_stencil(cells, cell, st);
          detail::gather_candidates(cells, st, cand);
          cur = cell;
        }
        PIndex* row = cand.row.data();
        const std::size_t m = detail::select_dispatch<D, false>(st.image, cand, xi, L, r2max, 0, row);
        put(i, row, m, over);
      }
      if (over) overflow.store(true, std::memory_order_relaxed);
    }
  });
}

namespace detail {
// Per-thread buffers of prune_list: flags and squared distances of a row, the kept ones' distances.
struct PruneScratch {
  std::vector<std::int32_t> keep;
  std::vector<double> r2, kept_r2;
  void ensure(std::size_t n) {
    if (keep.size() >= n) return;
    const std::size_t m = std::max<std::size_t>(64, n + n / 2);
    keep.resize(m);
    r2.resize(m);
    kept_r2.resize(m);
  }
};
#if defined(__GNUC__)
__attribute__((noinline))
#endif
inline PruneScratch& thread_prune_scratch() {
  static thread_local PruneScratch s;
  return s;
}
}  // namespace detail

// A list pruned to a smaller radius: row i of `out` holds the entries j of row i of `in` with
// |x_i - x_j|^2 < r2max, in their order in `in`. The squared distance is the pair loops' own
// (x_ij = x_i - x_j with the minimum image on periodic axes, summed as row_simd sums it), so the
// pruned rows are exactly the sources those loops would find within the radius. Rows i are the
// points xi (one per row of `in`), sources the points xs. `row_done(i, r2, m)` as for
// build_neighbor_list. `stage` is scratch of the caller (one index per entry of `in`). Each row is
// written by one thread into its own place: the output does not depend on the thread count.
template <int D, class RowFn = NoRowFn>
void prune_list(const NeighborList& in, const Box<D>& box, const CCols<D>& xi, const CCols<D>& xs, double r2max,
                NeighborList& out, std::vector<PIndex>& stage, std::vector<Offset>& scan_totals,
                RowFn&& row_done = {}) {
  constexpr bool kR2 = !std::is_same_v<std::decay_t<RowFn>, NoRowFn>;
  const std::size_t n = in.num_points();
  if (in.narrow) throw std::logic_error("prune_list: the input list is in the narrow form");
  out.narrow = false;
  std::vector<std::uint16_t>().swap(out.rel);
  std::vector<PIndex>().swap(out.base);
  out.offsets.resize(n + 1);
  out.offsets[0] = 0;
  stage.resize(in.indices.size());
  std::array<double, D> L{};
  bool per[3] = {false, false, false};
  for (int a = 0; a < D; ++a) {
    L[a] = box.hi[a] - box.lo[a];
    per[a] = box.periodic[a];
  }
  const auto nn = static_cast<std::int64_t>(n);
#pragma omp parallel
  {
    detail::PruneScratch& ps = detail::thread_prune_scratch();
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < nn; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const Offset b = in.offsets[i];
      const auto len = static_cast<std::size_t>(in.offsets[i + 1] - b);
      ps.ensure(len);
      const PIndex* idx = in.indices.data() + b;
      std::int32_t* keep = ps.keep.data();
      double* r2s = ps.r2.data();
      const double x0 = xi[0][i], x1 = xi[1][i], x2 = xi[D - 1][i];
      const double *s0 = xs[0], *s1 = xs[1], *s2 = xs[D - 1];
      const double L0 = L[0], L1 = L[1], L2 = L[D - 1];
      const bool p0 = per[0], p1 = per[1], p2 = per[D - 1];
#pragma omp simd
      for (std::size_t t = 0; t < len; ++t) {
        const auto j = static_cast<std::size_t>(idx[t]);
        double d0 = x0 - s0[j];
        if (p0) d0 = Box<D>::minimum_image_periodic(d0, L0);
        double d1 = x1 - s1[j];
        if (p1) d1 = Box<D>::minimum_image_periodic(d1, L1);
        double r2;
        if constexpr (D == 3) {
          double d2 = x2 - s2[j];
          if (p2) d2 = Box<D>::minimum_image_periodic(d2, L2);
          r2 = d0 * d0 + (d1 * d1 + d2 * d2);
        } else {
          r2 = d0 * d0 + d1 * d1;
        }
        keep[t] = r2 < r2max ? 1 : 0;
        if constexpr (kR2) r2s[t] = r2;
      }
      (void)x2, (void)s2, (void)L2, (void)p2;
      if constexpr (kR2) detail::compact_r2(r2s, keep, len, ps.kept_r2.data());
      const std::size_t m = detail::compact(idx, keep, len, stage.data() + b);
      out.offsets[i + 1] = static_cast<Offset>(m);
      if constexpr (kR2) row_done(i, ps.kept_r2.data(), m);
    }
  }
  detail::inclusive_scan_parallel(out.offsets.data() + 1, n, scan_totals);
  out.indices.resize(static_cast<std::size_t>(out.offsets[n]));
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < nn; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    const PIndex* src = stage.data() + in.offsets[i];
    std::copy(src, src + (out.offsets[i + 1] - out.offsets[i]), out.indices.data() + out.offsets[i]);
  }
}

// Pairs found block by block; `write` joins them in block order into two index arrays.
struct PairBlocks {
  std::vector<std::vector<std::array<PIndex, 2>>> parts;
  std::size_t total() const {
    std::size_t t = 0;
    for (const auto& p : parts) t += p.size();
    return t;
  }
  template <class OutT>
  void write(OutT* out_i, OutT* out_j) const {
    std::vector<std::size_t> start(parts.size() + 1, 0);
    for (std::size_t b = 0; b < parts.size(); ++b) start[b + 1] = start[b] + parts[b].size();
    const auto nb = static_cast<std::int64_t>(parts.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < nb; ++b) {
      std::size_t o = start[static_cast<std::size_t>(b)];
      for (const auto& pr : parts[static_cast<std::size_t>(b)]) {
        out_i[o] = pr[0];
        out_j[o] = pr[1];
        ++o;
      }
    }
  }
};

// Every unordered pair closer than the radius exactly once, as (i, j) with i < j.
template <int D>
PairBlocks find_pairs(const CellList<D>& cells) {
  const std::size_t n = cells.size();
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kBlock - 1) / detail::kBlock;
  PairBlocks out;
  out.parts.resize(nblocks);
  const auto& order = cells.order();
  const auto& start = cells.cell_start();
#pragma omp parallel for schedule(dynamic, 4)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    auto& buf = out.parts[static_cast<std::size_t>(b)];
    buf.reserve(detail::kBlock * 16);
    const std::size_t k0 = static_cast<std::size_t>(b) * detail::kBlock, k1 = std::min(n, k0 + detail::kBlock);
    for (std::size_t k = k0; k < k1; ++k) {
      const PIndex ik = order[k];
      cells.for_each_neighbor_cell(cells.cell_of_sorted(k), [&](std::int64_t c) {
        // Each pair is seen from both ends; keep it from the end that comes first in sorted order.
        for (Offset m = std::max<Offset>(start[c], static_cast<Offset>(k) + 1); m < start[c + 1]; ++m) {
          const auto mm = static_cast<std::size_t>(m);
          if (cells.distance2(k, mm) < r2max) {
            const PIndex jm = order[mm];
            buf.push_back(ik < jm ? std::array<PIndex, 2>{ik, jm} : std::array<PIndex, 2>{jm, ik});
          }
        }
      });
    }
  }
  return out;
}

}  // namespace edacsph
