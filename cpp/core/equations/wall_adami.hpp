// Generalized wall boundary condition (Adami, Hu & Adams 2012, J. Comput. Phys. 231, eqs. 22-23).
// For wall particle w, with sums over fluid neighbours f and x_wf = x_w - x_f:
//   p_w  = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf) / sum_f W_wf     (0 if no fluid near)
//   u~_w = sum_f u_f W_wf / sum_f W_wf,   ghost velocity u_g = 2 u_w - u~_w      (no slip)
// Walls here are fixed in place (a_w = 0) but may carry a prescribed tangential velocity u_w.
//
// Adami's ghost velocity mirrors the Shepard mean u~_w about u_w as if that mean sat as far from
// the surface as the wall particle, which holds for one layer only: a linear profile (Couette)
// is not continued through the wall and the wall shear is first-order in dx. The linear ghost
// velocity scales the mirror by the distances (Morris, Fox & Zhu 1997, J. Comput. Phys. 136,
// applied to the wall particle's Shepard mean instead of each pair):
//   u_g = u_w - (d_w / d_f) (u~_w - u_w),   d_f = (x_w - x~_w) . n_w - d_w,
// with x~_w = sum_f x_f W_wf / sum_f W_wf (where the Shepard mean of a linear field is exact),
// n_w the unit normal into the wall and d_w the wall particle's depth below the surface, so that
// u_g is the linear field continued to x_w. d_f is floored at a given distance (half a particle
// spacing: no fluid centre starts nearer the surface) so a mean that falls onto the surface,
// where the weights are small and the profile unknown, cannot blow the ghost up.
#pragma once

#include <algorithm>

#include "../types.hpp"

namespace edacsph::eq {

// Centroid: also sum W x_wf, the fluid's weighted centroid that only the linear ghost velocity reads.
template <int D, bool Centroid = false>
struct WallSums {
  double w = 0.0, pw = 0.0;
  Vec<D> rhox = Vec<D>::Zero(), uw = Vec<D>::Zero(), x = Vec<D>::Zero();
  void add(double W, double pf, double rhof, const Vec<D>& xwf, const Vec<D>& uf) {
    w += W;
    pw += pf * W;
    rhox += rhof * W * xwf;
    uw += W * uf;
    if constexpr (Centroid) x += W * xwf;
  }
};

// Shepard sums below this count as "no fluid near": the wall keeps p = 0 and a ghost velocity 2 u_w.
constexpr double kWallEmpty = 1e-14;

template <int D, bool C>
inline double adami_pressure(const WallSums<D, C>& s, const Vec<D>& g) {
  return s.w > kWallEmpty ? (s.pw + g.dot(s.rhox)) / s.w : 0.0;
}

template <int D, bool C>
inline Vec<D> adami_ghost_velocity(const WallSums<D, C>& s, const Vec<D>& uw) {
  const Vec<D> mean = s.w > kWallEmpty ? Vec<D>(s.uw / s.w) : Vec<D>::Zero();
  return 2.0 * uw - mean;
}

// The linear ghost velocity above. offset = d_w n_w, the wall particle's position less its foot on
// the surface (0: no surface known, Adami's mirror); d_floor > 0 is the least d_f.
template <int D>
inline Vec<D> linear_ghost_velocity(const WallSums<D, true>& s, const Vec<D>& uw, const Vec<D>& offset,
                                    double d_floor) {
  const double dw = offset.norm();
  if (!(s.w > kWallEmpty) || !(dw > 0.0)) return adami_ghost_velocity(s, uw);
  const Vec<D> mean = s.uw / s.w;
  const double df = std::max(d_floor, (s.x / s.w).dot(offset) / dw - dw);
  return uw - (dw / df) * (mean - uw);
}

}  // namespace edacsph::eq
