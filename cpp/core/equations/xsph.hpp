// XSPH velocity correction (Monaghan 1989, J. Comput. Phys. 82, 1-15; Monaghan 1992, ARAA 30;
// equation numbers not checked):
// particles move with u_i + du_i, nudged towards their neighbours' mean velocity,
//   du_i = -eps sum_j m_j u_ij W_ij / rhobar_ij,   rhobar_ij = (rho_i + rho_j)/2   (fluid sources).
// The momentum equation is unchanged: only the advection velocity is corrected.
#pragma once

#include "../sph/pair_term.hpp"

namespace edacsph::eq {

// The factor multiplying u_ij in du_i, with inv_rhobar = 2/(rho_i + rho_j).
inline double xsph_factor(double eps, double mj, double W, double inv_rhobar) { return -eps * mj * W * inv_rhobar; }

}  // namespace edacsph::eq

namespace edacsph {

// Term: the XSPH correction (xsph_factor above; WCSPH), over fluid sources only. eps: epsilon.
struct Xsph {
  static constexpr unsigned kOutputs = out::kXsph, kFactors = 0u;
  static constexpr bool kWallSources = false;
  double eps = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.x += eq::xsph_factor(eps, q.mj(), q.kern.W(q.r), 2.0 * q.inv_rho_sum());
  }
};

}  // namespace edacsph
