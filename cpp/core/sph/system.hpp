// A fluid particle array and an optional wall array in a Box, with their neighbour lists.
//
// The system owns no physics: schemes (schemes/*.hpp) are stages that gather over the lists kept
// here. Fluid particles are periodically re-sorted by cell so that neighbours sit close in memory.
//
// Lists with a skin (Verlet lists, set_skin): the fluid-fluid and fluid-wall lists are built with
// radius support + skin and kept while no fluid particle has moved more than skin/2 since the
// build (then no pair closer than the support can be missing from them: each end moved less than
// skin/2); the fluid is then re-sorted at each rebuild and only then. Every update prunes them to
// the support (prune_list, neighbors.hpp: one pass over the kept rows instead of a cell search),
// so ff() and fw() hold exactly the pairs within the support, as without a skin (in another
// order). The wall-fluid and wall-wall lists keep the skin: the loops over them weigh every
// source by the kernel, which is exactly zero beyond the support.
//
// Walls: walls are assumed not to move (they may carry a prescribed velocity), so their cell list
// is built once and the displacement test looks at the fluid only. Code that moves or replaces
// wall particles must call walls_changed(): the next update then rebuilds every list. The walls'
// list among themselves is not kept: only the walls' own kernel sums use it (the wall-wall part of
// their number density, the wall normals), which are found once from a list built for them and
// freed (kept, and rebuilt at each change, for walls that have moved: they change every step).
//
// Memory: the fluid-fluid list is built in place (build_neighbor_list_in_place: slots sized from
// the last build's row lengths), so that a build never holds the list twice, and without a skin in
// the narrow form (16-bit entries relative to a base per row) wherever its rows allow it.
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "../cell_list.hpp"
#include "../equations/density.hpp"
#include "../equations/wall_adami.hpp"
#include "../kernels.hpp"
#include "../neighbors.hpp"
#include "../particles.hpp"
#include "pair_loop.hpp"

namespace edacsph {

template <int D>
struct Names {
  static constexpr std::array<const char*, 3> acc{"au", "av", "aw"};
  static constexpr std::array<const char*, 3> ghost{"ug", "vg", "wg"};
  static constexpr std::array<const char*, 3> x0{"x0", "y0", "z0"};
  static constexpr std::array<const char*, 3> u0{"u0", "v0", "w0"};
  static constexpr std::array<const char*, 3> uhat{"uhat", "vhat", "what"};          // transport velocity
  static constexpr std::array<const char*, 3> transport{"auhat", "avhat", "awhat"};  // its acceleration
  static constexpr std::array<const char*, 3> xsph{"u_xsph", "v_xsph", "w_xsph"};    // XSPH correction
  static constexpr std::array<const char*, 3> normal{"nx", "ny", "nz"};              // wall normal (into the wall)
  static constexpr std::array<const char*, 3> offset{"dwx", "dwy", "dwz"};  // wall particle less its surface foot
};

template <int D>
std::array<const double*, D> cols(const ParticleArray<D>& pa, const std::array<const char*, 3>& names) {
  std::array<const double*, D> c{};
  for (int a = 0; a < D; ++a) c[a] = pa.data(names[a]);
  return c;
}
template <int D>
std::array<double*, D> mcols(ParticleArray<D>& pa, const std::array<const char*, 3>& names) {
  std::array<double*, D> c{};
  for (int a = 0; a < D; ++a) c[a] = pa.data(names[a]);
  return c;
}

template <int D>
class System {
 public:
  using PA = ParticleArray<D>;

  System(std::shared_ptr<PA> fluid, std::shared_ptr<PA> wall, const Box<D>& box, KernelKind kernel, double h)
      : fluid_(std::move(fluid)), wall_(std::move(wall)), box_(box), kernel_(kernel), h_(h) {
    if (!fluid_) throw InputError("system: a fluid particle array is required");
    if (!(h > 0.0) || !std::isfinite(h)) throw InputError("system: h must be a positive finite number");
    radius_ = kernel_support_factor(kernel) * h;
  }

  PA& fluid() { return *fluid_; }
  const PA& fluid() const { return *fluid_; }
  bool has_wall() const { return wall_ && wall_->size() > 0; }
  PA& wall() { return *wall_; }
  const PA& wall() const { return *wall_; }
  const Box<D>& box() const { return box_; }
  KernelKind kernel() const { return kernel_; }
  double h() const { return h_; }
  double radius() const { return radius_; }

  // The lists, checked against the arrays (check_lists): take them once per stage, outside
  // parallel regions.
  const NeighborList& ff() const { return check_lists(), ff_; }
  const NeighborList& fw() const { return check_lists(), fw_; }
  const NeighborList& wf() const { return check_lists(), wf_; }
  // The walls' list among themselves (not kept by the system: built here, a copy for inspection).
  NeighborList wall_wall_list() const {
    check_lists();
    NeighborList ww;
    if (has_wall()) build_neighbor_list(wcells_, true, ww);
    return ww;
  }
  // Passes of the in-place list builds (fluid-fluid, fluid-wall, wall-fluid) beyond one per build:
  // a first build counts its rows first; a row longer than its slot makes its list pass again.
  std::int64_t list_refills() const { return refills_; }

  // Throws unless the lists were built for the arrays as they are now: a stage on lists built for
  // other particle counts (an array resized from Python, rows replaced by an open boundary) would
  // index past the arrays. Every stage calls it before its loops.
  bool lists_current() const {
    return builds_ > 0 && !fluid_changed_ && built_nf_ == fluid_->size() && built_nw_ == (wall_ ? wall_->size() : 0);
  }
  void check_lists() const {
    if (lists_current()) return;
    const std::size_t nw = wall_ ? wall_->size() : 0;
    if (builds_ == 0) throw InputError("neighbour lists are not built: call update_neighbors before any stage");
    if (fluid_changed_ || built_nf_ != fluid_->size() || built_nw_ != nw)
      throw InputError("neighbour lists are stale: built for " + std::to_string(built_nf_) + " fluid and " +
                       std::to_string(built_nw_) + " wall particles, the arrays now hold " +
                       std::to_string(fluid_->size()) + " and " + std::to_string(nw) +
                       (fluid_changed_ ? " (fluid rows replaced)" : "") + ": call update_neighbors first");
  }

  // Throws unless the walls have the offset columns of the linear ghost velocity.
  void require_offsets(const char* stage) const {
    for (int a = 0; a < D; ++a)
      if (!wall_->has(Names<D>::offset[a]))
        throw InputError(std::string(stage) + ": the wall has no property '" + Names<D>::offset[a] +
                         "' (the linear ghost velocity needs dwx, dwy" + (D == 3 ? ", dwz" : "") + ")");
  }

  // Wrap fluid positions into the box on periodic axes.
  void wrap_fluid() {
#pragma omp parallel  // one region for every axis
    wrap_fluid_in_region();
  }

  // The same, called by every thread of an enclosing region: a barrier first (the positions may
  // have just been written by other threads), no barrier after. Scalar loops: almost no particle
  // needs wrapping, and a vectorised loop would evaluate the wrap's fmod branch for every lane.
  void wrap_fluid_in_region() {
    auto x = fluid_->positions();
    const auto n = static_cast<std::int64_t>(fluid_->size());
#pragma omp barrier
    for (int a = 0; a < D; ++a) {
      if (!box_.periodic[a]) continue;
      double* xa = x[a];
#pragma omp for schedule(static) nowait
      for (std::int64_t i = 0; i < n; ++i) xa[i] = box_.wrap(xa[i], a);
    }
  }

  // Wrap the fluid into the box on periodic axes and bring every neighbour list up to date: rebuilt
  // at every call without a skin (with `reorder`, after sorting the fluid by cell: all properties
  // move); with a skin, rebuilt (and the fluid re-sorted, whatever `reorder` says) only when the
  // lists are stale: some fluid particle moved more than skin/2 since the last build (or is not
  // finite, or left a closed axis: the build then reports it), or walls_changed() was called.
  // With a skin, every call then prunes the fluid-fluid and fluid-wall lists to the support.
  // With `fluid_density`, the fluid-fluid part of the number density, sum_j W_ij, is summed while
  // the list is built or pruned (the distances are at hand there) and kept for the next
  // number_density call, which then only adds the walls: one pass over the list and the positions
  // per step fewer. Returns whether the lists were rebuilt.
  bool update_neighbors(bool reorder, bool fluid_density = false) {
    ff_sigma_ready_ = false;
    forces_ready_ = false;  // captured forces belong to the fluid-wall list they were captured on
    if (skin_ > 0.0) {
      // particles created or removed: the kept lists hold the old numbering
      const bool rebuild = !lists_valid_ || fluid_changed_ || built_nf_ != fluid_->size() ||
                           built_nw_ != (wall_ ? wall_->size() : 0) || wrap_and_check_displacement();
      if (rebuild) {
        rebuild_lists(true, false, ffv_, fwv_);
        const auto x = fluid_->cpositions();
        const auto xr = mcols<D>(*fluid_, kRefNames);
        const auto n = static_cast<std::int64_t>(fluid_->size());
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i)
          for (int a = 0; a < D; ++a) xr[a][i] = x[a][i];
      }
      prune(fluid_density);
      return rebuild;
    }
    rebuild_lists(reorder, fluid_density, ff_, fw_);
    return true;
  }

  // Lists with a skin of `skin` (a length; 0: none, lists rebuilt at every update). The fluid gets
  // the columns x_nl, y_nl[, z_nl]: the positions of the last build, which move with the fluid when
  // it is sorted and which a restart needs (restore_lists). The next update rebuilds the lists.
  void set_skin(double skin) {
    if (!(skin >= 0.0) || !std::isfinite(skin))
      throw InputError("neighbour skin must be a non-negative finite length, got " + std::to_string(skin));
    for (int a = 0; a < D; ++a)
      if (box_.periodic[a] && radius_ + skin > 0.5 * box_.length(a))
        throw InputError("neighbour skin " + std::to_string(skin) + ": the support " + std::to_string(radius_) +
                         " plus the skin is more than half the periodic box length " + std::to_string(box_.length(a)) +
                         " along axis " + axis_name(a));
    skin_ = skin;
    if (skin_ > 0.0)
      for (int a = 0; a < D; ++a) fluid_->add_property(kRefNames[a]);
    lists_valid_ = false;
    walls_built_ = false;
  }
  double skin() const { return skin_; }
  // The fluid-fluid list in the narrow form (16 bits an entry, NeighborList) where its rows allow
  // it; off: always the wide one. The form changes the storage only, never a result.
  void set_narrow_lists(bool on) {
    narrow_ok_ = on;
    narrow_failed_ = false;
  }
  bool narrow_lists_allowed() const { return narrow_ok_; }
  bool narrow_lists() const { return ff_.narrow; }
  // The radius the lists are built with: the kernel support plus the skin.
  double list_radius() const { return radius_ + skin_; }
  // Rebuild the lists with a skin from the positions of their last build (x_nl, y_nl[, z_nl]) as a
  // restart finds them in a snapshot, without sorting: the same lists as the run had, so that
  // it rebuilds at the same steps and sums in the same order. (The next update prunes them.)
  void restore_lists() {
    if (!(skin_ > 0.0)) throw InputError("restore_lists: the lists have no skin");
    for (int a = 0; a < D; ++a)
      if (!fluid_->has(kRefNames[a]))
        throw InputError(std::string("restore_lists: the fluid has no property ") + kRefNames[a]);
    const auto xr = cols<D>(*fluid_, kRefNames);
    fcells_.build(box_, list_radius(), xr, fluid_->size());
    walls_built_ = false;
    ff_sigma_ready_ = false;
    row_len_.clear();
    build_lists(xr, false, ffv_, fwv_, false);
  }
  // Number of list builds so far (every update_neighbors without a skin).
  std::int64_t builds() const { return builds_; }

 private:
  // Bin the fluid (wrapping it on periodic axes), with `reorder` sort it by cell and bin again,
  // then build every list into ff, fw and the wall lists.
  void rebuild_lists(bool reorder, bool fluid_density, NeighborList& ff, NeighborList& fw) {
    fcells_.build_wrapping(box_, list_radius(), fluid_->positions(), fluid_->size());  // wraps the fluid too
    // the slots of the in-place build: the last build's row lengths with a margin, moved with the
    // particles when they are sorted (rows replaced: as replace_fluid_rows mapped them); another
    // particle count: unknown (a counting pass)
    const std::size_t n = fluid_->size();
    const auto nn = static_cast<std::int64_t>(n);
    const PIndex* perm = reorder ? fcells_.order().data() : nullptr;
    if (!fluid_changed_ && ff.offsets.size() == n + 1) {
      row_len_.resize(n);
      const Offset* off = ff.offsets.data();
      PIndex* len = row_len_.data();
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < nn; ++k) {
        const auto j = static_cast<std::size_t>(perm ? perm[k] : k);
        len[k] = row_slot(static_cast<PIndex>(off[j + 1] - off[j]));
      }
    } else if (fluid_changed_ && row_len_.size() == n && perm) {
      row_len_tmp_.resize(n);
#pragma omp parallel for schedule(static)
      for (std::int64_t k = 0; k < nn; ++k) row_len_tmp_[k] = row_len_[perm[k]];
      row_len_.swap(row_len_tmp_);
    } else if (row_len_.size() != n) {
      row_len_.clear();
    }
    if (reorder) {
      fluid_->permute(fcells_.order().data(), fluid_->size());
      fcells_.build(box_, list_radius(), fluid_->cpositions(), fluid_->size());
    }
    const bool same_rows = !reorder && !fluid_changed_;
    fluid_changed_ = false;  // every list below is rebuilt from the current particles
    build_lists(fluid_->cpositions(), fluid_density, ff, fw, same_rows);
  }

  // The lists with a skin pruned to the support at the current positions: ffv_ -> ff_ (with
  // fluid_density, the fluid-fluid number density summed over the kept entries, as a build does),
  // fwv_ -> fw_.
  void prune(bool fluid_density) {
    const auto xf = fluid_->cpositions();
    const double r2 = radius_ * radius_;
    if (fluid_density) {
      ff_sigma_.resize(fluid_->size());
      double* out = ff_sigma_.data();
      with_kernel<D>(kernel_, h_, [&](const auto& kern) {
        prune_list(ffv_, box_, xf, xf, r2, ff_, prune_stage_, prune_scan_,
                   [&kern, out](std::size_t i, double* r2s, std::size_t m) {
#pragma omp simd
                     for (std::size_t t = 0; t < m; ++t) r2s[t] = eq::number_density_term(kern, std::sqrt(r2s[t]));
                     out[i] = lane_sum(r2s, m);
                   });
      });
      ff_sigma_ready_ = true;
    } else {
      prune_list(ffv_, box_, xf, xf, r2, ff_, prune_stage_, prune_scan_);
    }
    if (has_wall()) {
      prune_list(fwv_, box_, xf, wall_->cpositions(), r2, fw_, prune_stage_, prune_scan_);
    } else {
      fw_ = fwv_;  // empty rows
    }
  }

 public:
  // Per-particle work arrays of the stages (e.g. 1/sigma of every source), kept here so that a
  // stage allocates nothing in a steady state. Array k is resized to n; call outside parallel code.
  std::vector<double>& work(std::size_t k, std::size_t n) {
    if (work_.size() <= k) work_.resize(k + 1);
    work_[k].resize(n);
    return work_[k];
  }

  // THE entry point for creating and removing fluid particles (open boundaries): new index k takes
  // old index rows[k] (ParticleArray::take). Every list, cell list and per-particle sum of the old
  // numbering is void after it: the next update_neighbors must rebuild them all from scratch
  // (`fluid_changed()` says so until then), and no stage may run before it.
  template <class IndexT>
  void replace_fluid_rows(const IndexT* rows, std::size_t n) {
    // the next build's slots: each new row's old row length, with a margin
    const NeighborList& last = skin_ > 0.0 ? ffv_ : ff_;
    if (!fluid_changed_ && last.offsets.size() == fluid_->size() + 1) {
      row_len_.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const auto j = static_cast<std::size_t>(rows[k]);
        row_len_[k] = j < fluid_->size() ? row_slot(static_cast<PIndex>(last.offsets[j + 1] - last.offsets[j])) : 0;
      }
    } else {
      row_len_.clear();
    }
    fluid_->take(rows, n);
    ff_sigma_ready_ = false;
    fluid_changed_ = true;
  }
  bool fluid_changed() const { return fluid_changed_; }

  // Wall particles moved or were replaced: the next update rebuilds every list (the walls' among
  // themselves too). The one place where code that moves walls tells the lists so.
  void walls_changed() {
    walls_built_ = false;
    lists_valid_ = false;
    walls_moved_ = true;
  }

  // Forces on wall particles. With capture on, the rate driver keeps, for every entry e of the
  // fluid-wall list, m_i times the momentum contribution of wall particle k to fluid particle i
  // (the force the wall exerts on the fluid), in full (pair_force(a)) and its grad W part
  // (pair_force(D + a): the pressure terms); reduce_wall_forces then gives each wall particle the
  // reaction, minus the sum of its entries in fluid-row order (a fixed order: deterministic).
  void capture_wall_forces(bool on) { capture_forces_ = on; }
  bool capturing_wall_forces() const { return capture_forces_ && has_wall(); }
  // Room for the entries of the current fluid-wall list (call outside parallel code).
  void prepare_pair_forces() {
    for (auto& v : pair_force_) v.resize(fw_.indices.size());
    forces_ready_ = false;
  }
  double* pair_force(int k) { return pair_force_[static_cast<std::size_t>(k)].data(); }
  void pair_forces_done() { forces_ready_ = true; }

  // The columns fx, fy[, fz] (total) and fpx, fpy[, fpz] (pressure part) of the walls: minus the
  // captured forces of their entries, summed per wall particle in the order of the fluid rows.
  // False (columns untouched) when no evaluation captured them since the last list update.
  bool reduce_wall_forces() {
    if (!has_wall() || !lists_current()) return false;
    static constexpr std::array<const char*, 6> names{"fx", "fy", "fz", "fpx", "fpy", "fpz"};
    for (int a = 0; a < D; ++a)
      for (int part = 0; part < 2; ++part)
        if (!wall_->has(names[static_cast<std::size_t>(part * 3 + a)]))
          throw InputError(std::string("wall forces: the walls have no property '") +
                           names[static_cast<std::size_t>(part * 3 + a)] + "'");
    if (!forces_ready_ || pair_force_[0].size() != fw_.indices.size()) return false;
    const std::size_t nw = wall_->size(), nf = fluid_->size();
    // entries by wall particle (a stable counting sort: fluid-row order within each)
    force_start_.assign(nw + 1, 0);
    for (const auto k : fw_.indices) ++force_start_[static_cast<std::size_t>(k) + 1];
    for (std::size_t k = 0; k < nw; ++k) force_start_[k + 1] += force_start_[k];
    force_order_.resize(fw_.indices.size());
    force_fill_.assign(force_start_.begin(), force_start_.end() - 1);
    for (std::size_t i = 0; i < nf; ++i)
      for (auto e = fw_.offsets[i]; e < fw_.offsets[i + 1]; ++e)
        force_order_[static_cast<std::size_t>(force_fill_[static_cast<std::size_t>(fw_.indices[e])]++)] =
            static_cast<std::int64_t>(e);
    std::array<double*, 2 * D> outc{};
    std::array<const double*, 2 * D> inc{};
    for (int a = 0; a < D; ++a) {
      outc[a] = wall_->data(names[static_cast<std::size_t>(a)]);
      outc[D + a] = wall_->data(names[static_cast<std::size_t>(3 + a)]);
    }
    for (int k = 0; k < 2 * D; ++k) inc[k] = pair_force_[static_cast<std::size_t>(k)].data();
    const std::int64_t* start = force_start_.data();
    const std::int64_t* order = force_order_.data();
    for_each_particle(nw, [&](std::size_t k) {
      for (int c = 0; c < 2 * D; ++c) {
        double s = 0.0;
        for (auto t = start[k]; t < start[k + 1]; ++t) s += inc[c][order[t]];
        outc[c][k] = -s;
      }
    });
    return true;
  }

  // Unit wall normals n_w into the wall (columns nx, ny[, nz]), from the gradient of the walls'
  // own kernel sum, sum_w' grad_w W_ww' = sum_w' F(r) x_ww', which points where the wall is
  // thicker: out of the fluid at the layers the fluid touches, and along the bisector at corners.
  // (The innermost layers, whose outer side is open, get the reverse direction; only pairs beyond
  // the surface layers, with little kernel weight, see them.) Where the sum vanishes, n_w = 0.
  // Computed when the wall lists were (re)built (walls are fixed), else a no-op.
  template <class K>
  void wall_normals(const K& kern) {
    if (!has_wall() || normals_ready_) return;
    check_lists();
    auto& w = *wall_;
    const auto xw = w.cpositions();
    const auto n = mcols<D>(w, Names<D>::normal);
    const NeighborList& ww = wall_wall(kern);
    for_each_particle(w.size(), [&](std::size_t k) {
      Vec<D> s = Vec<D>::Zero();
      for_each_pair(box_, ww, k, load<D>(xw, k), xw, [&](const Pair<D>& q) {
        if (q.r > 0.0) s += kern.F(q.r) * q.xij;  // F < 0: F x_kw' points towards w'
      });
      const double len = s.norm();
      const double tiny = 1e-9 * std::abs(kern.F(0.5 * radius_)) * radius_;
      store<D>(n, k, len > tiny ? Vec<D>(s / len) : Vec<D>::Zero());
    });
    normals_ready_ = true;
    drop_wall_wall();
  }

  // sigma = sum_j W_ij over fluid and walls, for fluid and (with `wall_sigma`, if any) wall
  // particles; rho = m sigma for the fluid when `set_rho`. Wall density is left as it is. Right
  // after update_neighbors(.., true) the fluid-fluid sums found there are used (once).
  template <class K>
  void number_density(const K& kern, bool set_rho, bool wall_sigma = true) {
    check_lists();
    auto& f = *fluid_;
    const auto xf = f.cpositions();
    double* sig = f.data("sigma");
    double* rho = set_rho ? f.data("rho") : nullptr;
    const double* m = f.data("m");
    const bool walls = has_wall();
    const auto xw = walls ? wall_->cpositions() : xf;
    // the fluid-fluid sums of the last update_neighbors(.., true), once
    const double* built = ff_sigma_ready_ && ff_sigma_.size() == f.size() ? ff_sigma_.data() : nullptr;
    ff_sigma_ready_ = false;
    if (built && !walls) {  // nothing to add: a plain elementwise pass
      for_each_particle_simd(f.size(), [=](std::size_t i) {
        sig[i] = built[i];
        if (rho) rho[i] = m[i] * built[i];
      });
      return;
    }
    for_each_particle_rows(f.size(), [&](std::size_t i, RowScratch& rs) {
      const Vec<D> xi = load<D>(xf, i);
      double s = built ? built[i] : row_kernel_sum(box_, ff_, i, xi, xf, kern, rs, 0.0);
      if (walls) s = row_kernel_sum(box_, fw_, i, xi, xw, kern, rs, s);
      sig[i] = s;
      if (rho) rho[i] = m[i] * s;
    });
    if (!walls || !wall_sigma) return;
    double* sw = wall_->data("sigma");
    // the wall-wall sums are fixed with the walls: found once (row_kernel_sum adds its row's total
    // to what it is given, so s + that total is the sum it would continue with)
    if (!ww_sigma_ready_) {
      wall_wall(kern);
      drop_wall_wall();
    }
    const double* self = ww_sigma_.data();
    for_each_particle_rows(wall_->size(), [&](std::size_t w, RowScratch& rs) {
      const Vec<D> xi = load<D>(xw, w);
      const double s = row_kernel_sum(box_, wf_, w, xi, xf, kern, rs, 0.0);
      sw[w] = s + self[w];
    });
  }

  // Adami 2012 wall pressure and ghost velocity (equations/wall_adami.hpp); clamp_p keeps p_w >= 0
  // (free surfaces: a negative wall pressure would glue fluid to the wall). d_floor > 0: the
  // linear ghost velocity instead of Adami's, from the wall columns dwx, dwy[, dwz]
  // (wall_surface_offsets), with d_floor the least distance of the fluid's mean from the surface.
  template <class K>
  void wall_bc(const K& kern, const Vec<D>& g, bool clamp_p, double d_floor = 0.0) {
    if (!has_wall()) return;
    check_lists();
    auto& f = *fluid_;
    auto& w = *wall_;
    const bool linear = d_floor > 0.0;
    if (linear) require_offsets("wall_bc");
    const auto xf = f.cpositions();
    const auto xw = w.cpositions();
    const auto uf = cols<D>(f, PA::velocity_names);
    const auto uw = cols<D>(w, PA::velocity_names);
    const auto ug = mcols<D>(w, Names<D>::ghost);
    const auto off = linear ? cols<D>(w, Names<D>::offset) : uw;
    const double* pf = f.data("p");
    const double* rhof = f.data("rho");
    double* pw = w.data("p");
    auto each_wall = [&](auto linear_tag) {
      constexpr bool lin = decltype(linear_tag)::value;
      for_each_particle(w.size(), [&](std::size_t k) {
        const Vec<D> xk = load<D>(xw, k);
        eq::WallSums<D, lin> s;
        for_each_pair(box_, wf_, k, xk, xf, [&](const Pair<D>& q) {
          const auto j = static_cast<std::size_t>(q.j);
          s.add(kern.W(q.r), pf[j], rhof[j], q.xij, load<D>(uf, j));
        });
        double p = eq::adami_pressure(s, g);
        if (clamp_p && p < 0.0) p = 0.0;
        pw[k] = p;
        const Vec<D> uk = load<D>(uw, k);
        if constexpr (lin)
          store<D>(ug, k, eq::linear_ghost_velocity(s, uk, load<D>(off, k), d_floor));
        else
          store<D>(ug, k, eq::adami_ghost_velocity(s, uk));
      });
    };
    if (linear)
      each_wall(std::true_type{});
    else
      each_wall(std::false_type{});
  }

  // The wall columns dwx, dwy[, dwz] (the offset d_w n_w of the linear ghost velocity) from the
  // present fluid, which must sit on the lattice that the walls continue (a scene's start): the
  // surface lies half a spacing (half_dx) short of the nearest fluid particle, along the line to
  // it, so offset = (x_w - x_f) (1 - half_dx / r_wf). Walls with no fluid particle within the
  // list radius, or one nearer than half_dx, get 0 (Adami's mirror). Found once per scene: the
  // scheme keeps the columns through restarts.
  void wall_surface_offsets(double half_dx) {
    if (!has_wall()) return;
    check_lists();
    if (!(half_dx > 0.0)) throw InputError("wall_surface_offsets: half_dx must be > 0, got " + std::to_string(half_dx));
    require_offsets("wall_surface_offsets");
    auto& w = *wall_;
    const auto xf = fluid_->cpositions();
    const auto xw = w.cpositions();
    const auto off = mcols<D>(w, Names<D>::offset);
    for_each_particle(w.size(), [&](std::size_t k) {
      double best = std::numeric_limits<double>::infinity();
      Vec<D> e = Vec<D>::Zero();
      for_each_pair(box_, wf_, k, load<D>(xw, k), xf, [&](const Pair<D>& q) {
        if (q.r < best) {  // the first of equal distances, in list order: deterministic
          best = q.r;
          e = q.xij;
        }
      });
      const bool found = std::isfinite(best) && best > half_dx;
      store<D>(off, k, found ? Vec<D>(e * (1.0 - half_dx / best)) : Vec<D>::Zero());
    });
  }

 private:
  // Every list from the fluid cell list (built from positions xs) and the walls; the fluid-fluid
  // and fluid-wall ones into ff and fw.
  // same_rows: the fluid kept its numbering since the last build (no sort, no rows replaced).
  void build_lists(const CCols<D>& xs, bool fluid_density, NeighborList& ff, NeighborList& fw, bool same_rows) {
    const double rl = list_radius();
    // the narrow form for the list the pair loops read directly; a list with a skin is pruned
    // (prune_list) into that one and stays wide
    const bool narrow = narrow_ok_ && !narrow_failed_ && skin_ == 0.0;
    if (fluid_density) {
      ff_sigma_.resize(fluid_->size());
      double* out = ff_sigma_.data();
      with_kernel<D>(kernel_, h_, [&](const auto& kern) {
        // the kernel values overwrite the distances in the builder's scratch (no per-row lookup of
        // a thread-local buffer: in a shared library each costs a call); beyond the support (a
        // skin's entries) the kernel is exactly 0
        refills_ += build_neighbor_list_in_place(
                        fcells_, true, ff, row_len_,
                        [&kern, out](std::size_t i, double* r2, std::size_t m) {
#pragma omp simd
                          for (std::size_t t = 0; t < m; ++t) r2[t] = eq::number_density_term(kern, std::sqrt(r2[t]));
                          out[i] = lane_sum(r2, m);
                        },
                        narrow) -
                    1;
      });
      ff_sigma_ready_ = true;
    } else {
      refills_ += build_neighbor_list_in_place(fcells_, true, ff, row_len_, NoRowFn{}, narrow) - 1;
    }
    // a scene whose rows outgrew the narrow form keeps the wide one (no failed pass per build)
    if (narrow && !ff.narrow) narrow_failed_ = true;
    if (has_wall()) {
      if (!walls_built_ || wcells_.size() != wall_->size()) {  // a resized wall: rebuilt too
        wcells_.build(box_, rl, wall_->cpositions(), wall_->size());
        if (!walls_moved_) wcells_.release_scratch();  // binned once
        walls_built_ = true;
        normals_ready_ = false;
        ww_sigma_ready_ = false;
        ww_built_ = false;
      }
      // in place too, in the slots of the last build's rows when the rows are the same particles
      // (row_len_ is free once the fluid-fluid list is built)
      query_slots(fw, fluid_->size(), same_rows);
      refills_ += build_query_list_in_place(wcells_, xs, fluid_->size(), fw, row_len_) - 1;
      query_slots(wf_, wall_->size(), true);  // wall rows: the same particles
      refills_ += build_query_list_in_place(fcells_, wall_->cpositions(), wall_->size(), wf_, row_len_) - 1;
    } else if (fw.offsets.size() != fluid_->size() + 1 || !fw.indices.empty()) {
      // empty rows (kept buffers: no allocation per step); with no entries every offset is 0, so a
      // list already empty for this many rows is left as it is
      fw.indices.clear();
      fw.offsets.assign(fluid_->size() + 1, 0);
    }
    ++builds_;
    built_nf_ = fluid_->size();
    built_nw_ = wall_ ? wall_->size() : 0;
    lists_valid_ = true;
  }

  // A row's slot in an in-place build: its last length and a margin (rows change by a few entries
  // a step; a longer one costs another pass).
  static PIndex row_slot(PIndex last) { return last + last / 32 + 2; }
  // The same for the fluid-wall and wall-fluid rows, many of which are empty and fill as the fluid
  // comes near (more margin relative to their length).
  static PIndex query_slot(PIndex last) { return last + last / 16 + 2; }
  // row_len_ <- the slots of a query list's next build: from its rows when they are the same
  // particles' (same), else none (a counting pass).
  void query_slots(const NeighborList& nl, std::size_t n, bool same) {
    if (!same || nl.offsets.size() != n + 1) {
      row_len_.clear();
      return;
    }
    row_len_.resize(n);
    const Offset* off = nl.offsets.data();
    PIndex* len = row_len_.data();
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i)
      len[i] = query_slot(static_cast<PIndex>(off[i + 1] - off[i]));
  }

  // The walls' list among themselves (built if it is not), with the walls' own kernel sums
  // sum_w' W_ww' (ww_sigma_) found over it. K is the system's kernel (the stages are called with it).
  template <class K>
  const NeighborList& wall_wall(const K& kern) {
    if (!ww_built_) {
      if (ww_len_.size() == wall_->size())  // walls that move: the last build's rows and a margin
        for (auto& l : ww_len_) l = row_slot(l);
      build_neighbor_list_in_place(wcells_, true, ww_, ww_len_);
      ww_built_ = true;
    }
    if (!ww_sigma_ready_) {
      const auto xw = wall_->cpositions();
      ww_sigma_.resize(wall_->size());
      double* out = ww_sigma_.data();
      for_each_particle_rows(wall_->size(), [&](std::size_t w, RowScratch& rs) {
        out[w] = row_kernel_sum(box_, ww_, w, load<D>(xw, w), xw, kern, rs, 0.0);
      });
      ww_sigma_ready_ = true;
    }
    return ww_;
  }
  // Free the walls' list among themselves, unless the walls move (then it is rebuilt every step).
  void drop_wall_wall() {
    if (walls_moved_) return;
    std::vector<PIndex>().swap(ww_.indices);
    std::vector<Offset>().swap(ww_.offsets);
    std::vector<PIndex>().swap(ww_len_);
    ww_.offsets.assign(1, 0);
    ww_built_ = false;
    wcells_.release_scratch();
  }

  // Wrap the fluid on periodic axes (as a build would) and tell whether the lists with a skin are
  // stale: some particle moved skin/2 or more from its position at the last build (minimum image
  // on periodic axes), or has a coordinate that is not finite or outside a closed axis (the build
  // then reports it). An "any" over the particles: the same answer in any order.
  bool wrap_and_check_displacement() {
    const auto x = fluid_->positions();
    const auto xr = cols<D>(*fluid_, kRefNames);
    const auto n = static_cast<std::int64_t>(fluid_->size());
    const double lim2 = 0.25 * skin_ * skin_;
    const Box<D> box = box_;
    int stale = 0;
#pragma omp parallel for schedule(static) reduction(| : stale)
    for (std::int64_t i = 0; i < n; ++i) {
      double d2 = 0.0;
      bool out = false;
      for (int a = 0; a < D; ++a) {
        double xa = x[a][i];
        if (box.periodic[a]) {
          xa = box.wrap(xa, a);
          x[a][i] = xa;
        } else {
          out = out || !(xa >= box.lo[a] && xa <= box.hi[a]);
        }
        const double d = box.minimum_image(xa - xr[a][i], a);
        d2 += d * d;
      }
      stale |= (out || !(d2 < lim2)) ? 1 : 0;
    }
    return stale != 0;
  }

  std::shared_ptr<PA> fluid_, wall_;
  Box<D> box_;
  KernelKind kernel_;
  double h_, radius_;
  CellList<D> fcells_, wcells_;
  NeighborList ff_, fw_, wf_, ww_;
  NeighborList ffv_, fwv_;  // with a skin: the fluid's lists of the last build, ff_ and fw_ pruned from them
  std::vector<PIndex> prune_stage_;
  std::vector<Offset> prune_scan_;
  bool walls_built_ = false;
  bool normals_ready_ = false;  // wall_normals computed for the current wall lists
  bool walls_moved_ = false;    // walls_changed() was called: walls that move keep their lists
  bool ww_built_ = false, ww_sigma_ready_ = false;
  std::vector<double> ww_sigma_;          // the walls' own kernel sums sum_w' W_ww' (number_density)
  std::vector<PIndex> row_len_, ww_len_;  // row lengths, the slots of the in-place builds
  std::vector<PIndex> row_len_tmp_;
  std::int64_t refills_ = 0;
  double skin_ = 0.0;
  bool narrow_ok_ = true, narrow_failed_ = false;
  bool lists_valid_ = false;  // lists with a skin: built, and no wall changed since
  std::int64_t builds_ = 0;
  std::size_t built_nf_ = 0, built_nw_ = 0;  // the array sizes the lists were built for
  static constexpr std::array<const char*, 3> kRefNames{"x_nl", "y_nl", "z_nl"};
  std::vector<double> ff_sigma_;  // fluid-fluid sum_j W_ij found by update_neighbors(.., true)
  bool ff_sigma_ready_ = false;
  bool fluid_changed_ = false;  // particles created or removed since the lists were built
  std::vector<std::vector<double>> work_;
  bool capture_forces_ = false, forces_ready_ = false;
  std::array<std::vector<double>, 2 * D> pair_force_;
  std::vector<std::int64_t> force_start_, force_order_, force_fill_;
};

}  // namespace edacsph
