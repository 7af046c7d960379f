// Neighbour queries on a CellList: a CSR neighbour list (every j within the radius of each i, for
// the SPH pair loop) and the list of unordered pairs (for users and tests).
//
// Work is split into fixed blocks of particles, independent of the thread count, and each block's
// results are concatenated in block order: the output is identical for any number of threads.
#pragma once

#include <array>
#include <vector>

#include "cell_list.hpp"
#include "parallel.hpp"

namespace edacsph {

// Compressed sparse rows: the neighbours of particle i are indices[offsets[i] .. offsets[i+1]).
struct NeighborList {
  std::vector<Offset> offsets{0};
  std::vector<PIndex> indices;
  std::size_t num_points() const { return offsets.size() - 1; }
  std::size_t num_entries() const { return indices.size(); }
};

namespace detail {
constexpr std::size_t kBlock = 1024;

}  // namespace detail

// Every j with |x_i - x_j| < radius (minimum image), for each particle i in input order; i itself is
// included when include_self. Within a row, neighbours come in cell-stencil order. Rows are found in
// cell-sorted order (neighbouring cells are then close in memory) and scattered to input order.
template <int D>
void build_neighbor_list(const CellList<D>& cells, bool include_self, NeighborList& out) {
  const std::size_t n = cells.size();
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kBlock - 1) / detail::kBlock;
  std::vector<std::vector<PIndex>> parts(nblocks);
  std::vector<Offset> row_start(n + 1, 0);  // start of sorted row k inside its block's buffer
  const auto& order = cells.order();
  const auto& start = cells.cell_start();
#pragma omp parallel for schedule(dynamic, 4)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    auto& buf = parts[static_cast<std::size_t>(b)];
    buf.reserve(detail::kBlock * 32);
    const std::size_t k0 = static_cast<std::size_t>(b) * detail::kBlock, k1 = std::min(n, k0 + detail::kBlock);
    for (std::size_t k = k0; k < k1; ++k) {
      row_start[k] = static_cast<Offset>(buf.size());
      cells.for_each_neighbor_cell(cells.cell_of_sorted(k), [&](std::int64_t c) {
        for (Offset m = start[c]; m < start[c + 1]; ++m) {
          const auto mm = static_cast<std::size_t>(m);
          if (mm == k) {
            if (include_self) buf.push_back(order[mm]);
          } else if (cells.distance2(k, mm) < r2max) {
            buf.push_back(order[mm]);
          }
        }
      });
    }
  }
  // Row lengths in input order, then offsets, then copy each row to its place.
  out.offsets.assign(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t b = k / detail::kBlock;
    const Offset end = (k + 1 < n && (k + 1) / detail::kBlock == b) ? row_start[k + 1]
                                                                     : static_cast<Offset>(parts[b].size());
    out.offsets[static_cast<std::size_t>(order[k]) + 1] = end - row_start[k];
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.indices.resize(static_cast<std::size_t>(out.offsets[n]));
#pragma omp parallel for schedule(static)
  for (std::int64_t kk = 0; kk < static_cast<std::int64_t>(n); ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    const auto& buf = parts[k / detail::kBlock];
    const auto i = static_cast<std::size_t>(order[k]);
    const Offset len = out.offsets[i + 1] - out.offsets[i];
    std::copy_n(buf.begin() + row_start[k], len, out.indices.begin() + out.offsets[i]);
  }
}

// For each of n target points (coordinates tgt[a][i]), every binned point of `cells` closer than the
// radius: a list from one particle array to another (fluid -> wall, wall -> fluid).
template <int D>
void build_query_list(const CellList<D>& cells, const CCols<D>& tgt, std::size_t n,
                      NeighborList& out) {
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kBlock - 1) / detail::kBlock;
  std::vector<std::vector<PIndex>> parts(nblocks);
  out.offsets.assign(n + 1, 0);
  const auto& order = cells.order();
  const auto& start = cells.cell_start();
  const Box<D>& box = cells.box();
#pragma omp parallel for schedule(dynamic, 4)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    auto& buf = parts[static_cast<std::size_t>(b)];
    const std::size_t i0 = static_cast<std::size_t>(b) * detail::kBlock, i1 = std::min(n, i0 + detail::kBlock);
    for (std::size_t i = i0; i < i1; ++i) {
      Vec<D> xi;
      for (int a = 0; a < D; ++a) xi[a] = box.periodic[a] ? box.wrap(tgt[a][i], a) : tgt[a][i];
      const std::size_t before = buf.size();
      cells.for_each_neighbor_cell(cells.cell_of_point(xi), [&](std::int64_t c) {
        for (Offset m = start[c]; m < start[c + 1]; ++m) {
          double r2 = 0.0;
          for (int a = 0; a < D; ++a) {
            const double d = box.minimum_image(cells.sorted_coords(a)[m] - xi[a], a);
            r2 += d * d;
          }
          if (r2 < r2max) buf.push_back(order[static_cast<std::size_t>(m)]);
        }
      });
      out.offsets[i + 1] = static_cast<Offset>(buf.size() - before);
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.indices.clear();
  out.indices.reserve(static_cast<std::size_t>(out.offsets[n]));
  for (auto& p : parts) out.indices.insert(out.indices.end(), p.begin(), p.end());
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
