// Cell-linked list over a Box<D>: particles binned into cells no smaller than the search radius,
// counting-sorted by cell in O(N), with a sorted copy of the coordinates so that the inner loop
// of a neighbour query reads contiguous memory.
//
// Periodic axes are searched through minimum-image displacements; when a periodic axis has fewer
// than three cells, the stencil is deduplicated so that no cell (hence no pair) is visited twice.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "box.hpp"
#include "parallel.hpp"
#include "types.hpp"

namespace edacsph {

template <int D>
class CellList {
 public:
  // Bin n particles whose coordinates are the columns pos[0..D). Coordinates on periodic axes may lie
  // outside the box (they are wrapped); on other axes they must lie within [lo, hi].
  // Coordinate a of particle i is pos[a][i * stride] (stride 1 for property columns, D for an (N, D) array).
  void build(const Box<D>& box, double radius, const std::array<const double*, D>& pos, std::size_t n,
             std::size_t stride = 1) {
    build_impl(box, radius, pos, n, stride, nullptr);
  }

  // As build, for property columns, and also wrapping the columns themselves in place on periodic
  // axes (the same values build bins): a particle array's positions are wrapped in the pass that
  // reads them for binning, not in a pass of their own.
  void build_wrapping(const Box<D>& box, double radius, const std::array<double*, D>& pos, std::size_t n) {
    std::array<const double*, D> cpos{};
    for (int a = 0; a < D; ++a) cpos[a] = pos[a];
    build_impl(box, radius, cpos, n, 1, &pos);
  }

  std::size_t size() const { return n_; }
  double radius() const { return radius_; }
  const Box<D>& box() const { return box_; }
  std::int64_t num_cells() const { return ncells_; }
  const std::array<std::int64_t, D>& cells_per_axis() const { return nc_; }
  // Sorted position k -> particle index.
  const std::vector<PIndex>& order() const { return order_; }
  const std::vector<Offset>& cell_start() const { return cell_start_; }
  // Wrapped coordinates in sorted order.
  const double* sorted_coords(int a) const { return xs_[a].data(); }
  std::int64_t cell_of_sorted(std::size_t k) const { return cell_sorted_[k]; }  // kept in 32 bits

  // Call f(c) for every distinct cell c in the 3^D stencil around cell `cell`.
  template <class F>
  void for_each_neighbor_cell(std::int64_t cell, F&& f) const {
    std::array<std::array<std::int64_t, 3>, D> cand{};
    std::array<int, D> count{};
    std::int64_t rest = cell;
    for (int a = D - 1; a >= 0; --a) {
      const std::int64_t c = rest % nc_[a];
      rest /= nc_[a];
      int m = 0;
      for (int off = -1; off <= 1; ++off) {
        std::int64_t cc = c + off;
        if (box_.periodic[a]) {
          cc = (cc + nc_[a]) % nc_[a];
        } else if (cc < 0 || cc >= nc_[a]) {
          continue;
        }
        bool dup = false;
        for (int t = 0; t < m; ++t) dup = dup || cand[a][t] == cc;
        if (!dup) cand[a][m++] = cc;
      }
      count[a] = m;
    }
    if constexpr (D == 2) {
      for (int i = 0; i < count[0]; ++i)
        for (int j = 0; j < count[1]; ++j) f(cand[0][i] * nc_[1] + cand[1][j]);
    } else {
      for (int i = 0; i < count[0]; ++i)
        for (int j = 0; j < count[1]; ++j)
          for (int k = 0; k < count[2]; ++k) f((cand[0][i] * nc_[1] + cand[1][j]) * nc_[2] + cand[2][k]);
    }
  }

  // The cell holding an arbitrary point (wrapped on periodic axes, clamped to the grid elsewhere:
  // a point beyond the grid still finds every binned point within the radius through the edge cells).
  std::int64_t cell_of_point(const Vec<D>& x) const {
    std::int64_t c = 0;
    for (int a = 0; a < D; ++a) {
      const double w = box_.periodic[a] ? box_.wrap(x[a], a) : x[a];
      const double f = std::floor((w - glo_[a]) * inv_w_[a]);
      const auto ca = static_cast<std::int64_t>(std::clamp(f, 0.0, static_cast<double>(nc_[a] - 1)));
      c = c * nc_[a] + ca;
    }
    return c;
  }

  // Whether a point (wrapped on periodic axes) is farther than the radius from every binned point
  // along some closed axis: a query from it finds nothing. With a relative margin, so that a point
  // it passes is farther in the distances of the searches whatever their rounding.
  bool beyond_reach(const std::array<double, D>& x) const {
    const double r = radius_ * (1.0 + 1e-9);
    for (int a = 0; a < D; ++a)
      if (!box_.periodic[a] && (ext_lo_[a] - x[a] > r || x[a] - ext_hi_[a] > r)) return true;
    return false;
  }

  // Free the binning's scratch and the builders' (a cell list binned once, e.g. fixed walls': what
  // a later build needs is allocated again).
  void release_scratch() {
    std::vector<Offset>().swap(counts_);
    std::vector<std::vector<PIndex>>().swap(scratch_.parts);
    std::vector<Offset>().swap(scratch_.row_start);
  }

  // Minimum-image squared distance between sorted positions k and m.
  double distance2(std::size_t k, std::size_t m) const {
    double r2 = 0.0;
    for (int a = 0; a < D; ++a) {
      const double d = box_.minimum_image(xs_[a][m] - xs_[a][k], a);
      r2 += d * d;
    }
    return r2;
  }

 private:
  void build_impl(const Box<D>& box, double radius, const std::array<const double*, D>& pos, std::size_t n,
                  std::size_t stride, const std::array<double*, D>* back) {
    if (!(radius > 0.0) || !std::isfinite(radius)) throw InputError("radius must be a positive finite number");
    if (n > static_cast<std::size_t>(std::numeric_limits<PIndex>::max()))
      throw InputError("too many particles for 32-bit neighbour indices");
    box_ = box;
    radius_ = radius;
    n_ = n;
    for (int a = 0; a < D; ++a) {
      if (box.periodic[a] && radius > 0.5 * box.length(a))
        throw InputError(std::string("radius ") + std::to_string(radius) +
                         " is more than half the periodic box length " + std::to_string(box.length(a)) +
                         " along axis " + axis_name(a));
      xs_[a].resize(n);
    }
    wrap_and_bound(pos, stride, back);
    size_grid();
    bin(pos, stride);
  }

  // The extent of the wrapped coordinates (written into *back, if given), every axis in one
  // parallel region; then the first bad point, if any, is reported.
  void wrap_and_bound(const std::array<const double*, D>& pos, std::size_t stride, const std::array<double*, D>* back) {
    const auto n = static_cast<std::int64_t>(n_);
    std::array<double, D> lo, hi;
    std::array<std::int64_t, D> bad;  // per axis: the first point that is not finite or lies outside a closed axis
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    bad.fill(n);
#pragma omp parallel
    for (int a = 0; a < D; ++a) {
      const bool per = box_.periodic[a];
      const double blo = box_.lo[a], bhi = box_.hi[a];
      const double* src = pos[a];
      double* wb = back && per ? (*back)[a] : nullptr;
      double l = std::numeric_limits<double>::infinity(), h = -l;  // this thread's share
      std::int64_t b = n;
#pragma omp for schedule(static) nowait
      for (std::int64_t i = 0; i < n; ++i) {
        const double x = src[static_cast<std::size_t>(i) * stride];
        if (!std::isfinite(x) || (!per && (x < blo || x > bhi))) {
          b = std::min(b, i);
          continue;
        }
        const double w = per ? box_.wrap(x, a) : x;
        if (wb) wb[i] = w;
        l = std::min(l, w);
        h = std::max(h, w);
      }
      // min and max are exact, so the combined bounds do not depend on the thread count
#pragma omp critical(edacsph_cell_bounds)
      {
        lo[a] = std::min(lo[a], l);
        hi[a] = std::max(hi[a], h);
        bad[a] = std::min(bad[a], b);
      }
    }
    for (int a = 0; a < D; ++a) {
      ext_lo_[a] = lo[a];
      ext_hi_[a] = hi[a];
    }
    for (int a = 0; a < D; ++a) {
      if (bad[a] < n) {
        const auto i = static_cast<std::size_t>(bad[a]);
        const double x = pos[a][i * stride];
        if (!std::isfinite(x))
          throw InputError(std::string("coordinate ") + axis_name(a) + " of point " + std::to_string(i) +
                           " is not finite");
        throw InputError(std::string("point ") + std::to_string(i) + " lies outside the box along axis " +
                         axis_name(a) + ": " + std::to_string(x) + " not in [" + std::to_string(box_.lo[a]) + ", " +
                         std::to_string(box_.hi[a]) + "]");
      }
      // The grid covers the whole box on periodic axes, and only the points' extent on the others
      // (clustered points in a large box then still get small cells).
      if (box_.periodic[a] || n_ == 0) {
        glo_[a] = box_.lo[a];
        glen_[a] = box_.length(a);
      } else {
        glo_[a] = lo[a];
        glen_[a] = hi[a] - lo[a];
      }
    }
  }

  void size_grid() {
    // Cells at least `radius` wide; coarsen only if the grid would hold far more cells than points.
    // (and at most 2^31 - 1 cells: cell keys are kept in 32 bits)
    const double max_cells = std::min<double>(std::max<double>(1024.0, 4.0 * static_cast<double>(n_)),
                                              static_cast<double>(std::numeric_limits<std::int32_t>::max()));
    double width = radius_;
    for (;;) {
      double total = 1.0;
      std::array<double, D> ncd{};
      for (int a = 0; a < D; ++a) {
        ncd[a] = std::max(1.0, std::floor(glen_[a] / width));
        total *= ncd[a];
      }
      if (total <= max_cells) {
        for (int a = 0; a < D; ++a) nc_[a] = static_cast<std::int64_t>(ncd[a]);
        break;
      }
      width *= 1.5;
    }
    ncells_ = 1;
    for (int a = 0; a < D; ++a) {
      inv_w_[a] = static_cast<double>(nc_[a]) / (glen_[a] > 0.0 ? glen_[a] : 1.0);
      ncells_ *= nc_[a];
    }
  }

  // Wrapped coordinate a of point i (wrap is the identity on closed axes and on wrapped values, so
  // positions already wrapped into *back read the same).
  static double coord(const Box<D>& box, const std::array<const double*, D>& pos, std::size_t stride, int a,
                      std::size_t i) {
    return box.wrap(pos[a][i * stride], a);
  }

  std::int64_t cell_index(const std::array<const double*, D>& pos, std::size_t stride, std::size_t i) const {
    std::int64_t c = 0;
    for (int a = 0; a < D; ++a) {
      auto ca = static_cast<std::int64_t>((coord(box_, pos, stride, a, i) - glo_[a]) * inv_w_[a]);
      ca = std::clamp<std::int64_t>(ca, 0, nc_[a] - 1);  // points on the upper face
      c = c * nc_[a] + ca;
    }
    return c;
  }

  // Every buffer is a member, so rebuilding a list of the same size allocates nothing.
  // A stable counting sort by cell, in parallel: each thread counts the cells of its contiguous
  // chunk of particles, the chunks' counts are laid out cell by cell in thread order, and each
  // thread scatters its chunk in order. Particles keep their relative order within a cell, so the
  // result is the same as a serial stable sort whatever the thread count. The cell of a point is
  // found again in the scatter rather than kept (8 bytes a point less), and the sorted coordinates
  // are gathered from the input at the end.
  void bin(const std::array<const double*, D>& pos, std::size_t stride) {
    cell_start_.assign(static_cast<std::size_t>(ncells_) + 1, 0);
    const auto n = static_cast<std::int64_t>(n_);
    order_.resize(n_);
    cell_sorted_.resize(n_);
    const auto nc = static_cast<std::size_t>(ncells_);
    // The per-thread counts cost nthreads x ncells: only when the grid is not much larger than
    // the particle count (very sparse points in a huge box take the serial path).
    const int T = static_cast<std::size_t>(ncells_) <= 2 * n_ + 1024 ? max_threads() : 1;
    counts_.assign(static_cast<std::size_t>(T) * nc, 0);
#pragma omp parallel num_threads(T)
    {
      const int t = thread_num(), nt = num_threads();
      const std::int64_t chunk = (n + nt - 1) / nt;
      const std::int64_t i0 = std::min(n, t * chunk), i1 = std::min(n, i0 + chunk);
      Offset* cnt = counts_.data() + static_cast<std::size_t>(t) * nc;
      for (std::int64_t i = i0; i < i1; ++i) ++cnt[cell_index(pos, stride, static_cast<std::size_t>(i))];
#pragma omp barrier
#pragma omp single
      {
        // cell by cell, thread by thread: each (thread, cell) count becomes that chunk's start
        Offset run = 0;
        for (std::size_t c = 0; c < nc; ++c) {
          cell_start_[c] = run;
          for (int u = 0; u < nt; ++u) {
            Offset& k = counts_[static_cast<std::size_t>(u) * nc + c];
            const Offset len = k;
            k = run;
            run += len;
          }
        }
        cell_start_[nc] = run;
      }
      for (std::int64_t i = i0; i < i1; ++i) {
        const std::int64_t c = cell_index(pos, stride, static_cast<std::size_t>(i));
        const auto k = static_cast<std::size_t>(cnt[c]++);
        order_[k] = static_cast<PIndex>(i);
        cell_sorted_[k] = static_cast<std::int32_t>(c);
      }
    }
#pragma omp parallel  // one region for every axis
    for (int a = 0; a < D; ++a) {
      double* xa = xs_[a].data();
#pragma omp for schedule(static) nowait
      for (std::int64_t k = 0; k < n; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        xa[ku] = coord(box_, pos, stride, a, static_cast<std::size_t>(order_[ku]));
      }
    }
  }

  using Column = std::vector<double>;
  std::vector<Offset> counts_;  // per-thread cell counts, then chunk starts (bin)
  Box<D> box_;
  double radius_ = 0.0;
  std::size_t n_ = 0;
  Vec<D> glo_ = Vec<D>::Zero(), glen_ = Vec<D>::Ones(), inv_w_ = Vec<D>::Ones();
  std::array<std::int64_t, D> nc_{};
  std::int64_t ncells_ = 0;
  std::vector<Offset> cell_start_;
  std::vector<PIndex> order_;
  std::array<double, D> ext_lo_{}, ext_hi_{};  // the binned points' extent
  std::vector<std::int32_t> cell_sorted_;
  std::array<Column, D> xs_;

 public:
  // Scratch space of the neighbour builders (neighbors.hpp), kept with the cell list so that
  // rebuilding lists every step reuses it instead of allocating. Not part of the list's state.
  struct Scratch {
    std::vector<std::vector<PIndex>> parts;  // per block of rows
    std::vector<Offset> used;                // entries used in each part
    std::vector<Offset> row_start;           // start of each row in its part
    std::vector<Offset> scan_totals;         // per-thread totals of the offsets' parallel scan
    std::atomic<bool> busy{false};
    Scratch() = default;
    Scratch(const Scratch&) {}  // a copied cell list starts with empty scratch
    Scratch& operator=(const Scratch&) { return *this; }
  };
  Scratch& scratch() const { return scratch_; }

 private:
  mutable Scratch scratch_;
};

}  // namespace edacsph
