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

// Concatenate per-block buffers in block order.
template <class T>
void concatenate(std::vector<std::vector<T>>& parts, std::vector<T>& out) {
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  out.resize(total);
  std::vector<std::size_t> start(parts.size() + 1, 0);
  for (std::size_t b = 0; b < parts.size(); ++b) start[b + 1] = start[b] + parts[b].size();
  const auto nb = static_cast<std::int64_t>(parts.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < nb; ++b) {
    std::copy(parts[b].begin(), parts[b].end(), out.begin() + static_cast<std::ptrdiff_t>(start[b]));
    std::vector<T>().swap(parts[b]);
  }
}
}  // namespace detail

// Every j with |x_i - x_j| < radius (minimum image), for each particle i in input order; i itself is
// included when include_self. Within a row, neighbours come in cell-stencil order.
template <int D>
void build_neighbor_list(const CellList<D>& cells, bool include_self, NeighborList& out) {
  const std::size_t n = cells.size();
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kBlock - 1) / detail::kBlock;
  std::vector<std::vector<PIndex>> parts(nblocks);
  out.offsets.assign(n + 1, 0);
  const auto& order = cells.order();
  const auto& rank = cells.rank();
  const auto& start = cells.cell_start();
#pragma omp parallel for schedule(dynamic, 4)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    auto& buf = parts[static_cast<std::size_t>(b)];
    buf.reserve(detail::kBlock * 32);
    const std::size_t i0 = static_cast<std::size_t>(b) * detail::kBlock, i1 = std::min(n, i0 + detail::kBlock);
    for (std::size_t i = i0; i < i1; ++i) {
      const auto k = static_cast<std::size_t>(rank[i]);
      const std::size_t before = buf.size();
      cells.for_each_neighbor_cell(cells.cell_of_sorted(k), [&](std::int64_t c) {
        for (Offset m = start[c]; m < start[c + 1]; ++m) {
          const auto mm = static_cast<std::size_t>(m);
          if (mm == k) {
            if (include_self) buf.push_back(order[mm]);
            continue;
          }
          if (cells.distance2(k, mm) < r2max) buf.push_back(order[mm]);
        }
      });
      out.offsets[i + 1] = static_cast<Offset>(buf.size() - before);
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  detail::concatenate(parts, out.indices);
}

// Every unordered pair closer than the radius exactly once, as (i, j) with i < j.
template <int D>
void find_pairs(const CellList<D>& cells, std::vector<std::array<PIndex, 2>>& pairs) {
  const std::size_t n = cells.size();
  const double r2max = cells.radius() * cells.radius();
  const std::size_t nblocks = (n + detail::kBlock - 1) / detail::kBlock;
  std::vector<std::vector<std::array<PIndex, 2>>> parts(nblocks);
  const auto& order = cells.order();
  const auto& start = cells.cell_start();
#pragma omp parallel for schedule(dynamic, 4)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(nblocks); ++b) {
    auto& buf = parts[static_cast<std::size_t>(b)];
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
  detail::concatenate(parts, pairs);
}

}  // namespace edacsph
