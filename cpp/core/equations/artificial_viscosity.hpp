// Monaghan's artificial viscosity (Monaghan 1992, ARAA 30, 543-574; Monaghan 2005, Rep. Prog. Phys.
// 68; equation numbers not checked):
//   du_i/dt += -sum_j m_j Pi_ij grad_i W_ij,
//   Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij   if u_ij . x_ij < 0, else 0,
//   mu_ij = h u_ij . x_ij / (r^2 + eta2),  eta2 = 0.01 h^2,
//   cbar_ij = (c_i + c_j)/2, rhobar_ij = (rho_i + rho_j)/2.
// Only approaching pairs are damped; the pair term is symmetric, so momentum is conserved.
#pragma once

#include "../sph/pair_term.hpp"

namespace edacsph::eq {

// mu_ij, from h, u_ij . x_ij and ir2 = 1/(r^2 + eta2).
inline double monaghan_av_mu(double h, double uij_dot_xij, double ir2) { return h * uij_dot_xij * ir2; }

// The scalar s of the contribution s * grad_i W_ij, -m_j Pi_ij, with inv_rhobar = 2/(rho_i + rho_j).
// The pair's own test: zero unless it approaches (u_ij . x_ij < 0).
inline double monaghan_av(double mj, double alpha, double beta, double cbar, double mu, double inv_rhobar,
                          double uij_dot_xij) {
  const double s = -mj * (-alpha * cbar * mu + beta * mu * mu) * inv_rhobar;
  return uij_dot_xij < 0.0 ? s : 0.0;
}

}  // namespace edacsph::eq

namespace edacsph {

// Term: Monaghan's artificial viscosity (above). PER_PARTICLE_C: cbar_ij = (c_i + c_j)/2 from the
// sound-speed column cs (WCSPH); otherwise the constant c0 on both sides (EDAC, whose c_s is fixed).
// rhobar_ij enters as 2 (1/(rho_i + rho_j)), which equals 2/(rho_i + rho_j) to the bit (a factor 2
// is exact) and shares the reciprocal of the other terms.
template <bool PER_PARTICLE_C>
struct ArtificialViscosity {
  static constexpr unsigned kOutputs = out::kGradW, kFactors = PER_PARTICLE_C ? factor::kSoundSpeed : 0u;
  static constexpr bool kWallSources = true;
  double alpha = 0.0, beta = 0.0, h = 0.0, c0 = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    const double uxd = q.du_dot_x();
    const double cbar = PER_PARTICLE_C ? 0.5 * (q.d.c + q.s.cs[q.j]) : c0;
    e.s += eq::monaghan_av(q.mj(), alpha, beta, cbar, eq::monaghan_av_mu(h, uxd, q.ir2), 2.0 * q.inv_rho_sum(), uxd);
  }
};

}  // namespace edacsph
