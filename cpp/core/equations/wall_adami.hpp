// Generalized wall boundary condition (Adami, Hu & Adams 2012, J. Comput. Phys. 231, eqs. 22-23).
// For wall particle w, with sums over fluid neighbours f and x_wf = x_w - x_f:
//   p_w  = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf) / sum_f W_wf     (0 if no fluid near)
//   u~_w = sum_f u_f W_wf / sum_f W_wf,   ghost velocity u_g = 2 u_w - u~_w      (no slip)
// Walls here are fixed in place (a_w = 0) but may carry a prescribed tangential velocity u_w.
#pragma once

#include "../types.hpp"

namespace edacsph::eq {

template <int D>
struct WallSums {
  double w = 0.0, pw = 0.0;
  Vec<D> rhox = Vec<D>::Zero(), uw = Vec<D>::Zero();
  void add(double W, double pf, double rhof, const Vec<D>& xwf, const Vec<D>& uf) {
    w += W;
    pw += pf * W;
    rhox += rhof * W * xwf;
    uw += W * uf;
  }
};

// Shepard sums below this count as "no fluid near": the wall keeps p = 0 and a ghost velocity 2 u_w.
constexpr double kWallEmpty = 1e-14;

template <int D>
inline double adami_pressure(const WallSums<D>& s, const Vec<D>& g) {
  return s.w > kWallEmpty ? (s.pw + g.dot(s.rhox)) / s.w : 0.0;
}

template <int D>
inline Vec<D> adami_ghost_velocity(const WallSums<D>& s, const Vec<D>& uw) {
  const Vec<D> mean = s.w > kWallEmpty ? Vec<D>(s.uw / s.w) : Vec<D>::Zero();
  return 2.0 * uw - mean;
}

}  // namespace edacsph::eq
