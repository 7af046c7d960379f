// Continuity equation and density diffusion. grad_i W_ij = F(r) x_ij, Fij = x_ij . grad_i W_ij
// (negative), ir2 = 1/(r^2 + eta2) with eta2 = 0.01 h^2.
#pragma once

#include "../sph/pair_term.hpp"

namespace edacsph::eq {

// Continuity in the usual SPH form (Monaghan 1992, ARAA 30, 543-574; Monaghan 2005, Rep. Prog.
// Phys. 68, 1703-1759; equation numbers not checked):
//   drho_i/dt = sum_j m_j u_ij . grad_i W_ij,   u_ij = u_i - u_j
inline double continuity(double mj, double uij_dot_gradW) { return mj * uij_dot_gradW; }

// Density diffusion of Molteni & Colagrossi (2009, Comput. Phys. Commun. 180, 861-872; the
// delta-SPH term of Marrone et al. 2011, CMAME 200, without their renormalised-gradient correction):
//   drho_i/dt += delta h c0 sum_j psi_ij . grad_i W_ij V_j,   psi_ij = 2 (rho_j - rho_i) x_ji/|x_ji|^2
// With x_ji = -x_ij this is delta h c0 sum_j 2 (rho_i - rho_j) Fij/(r^2 + eta2) V_j, V_j = m_j/rho_j:
// a Laplacian of rho (Fij < 0, so rho_i > rho_j lowers rho_i). `two_dhc` = 2 delta h c0.
inline double density_diffusion(double two_dhc, double rhoi_minus_rhoj, double Fij, double ir2, double Vj) {
  return two_dhc * rhoi_minus_rhoj * Fij * ir2 * Vj;
}

}  // namespace edacsph::eq

namespace edacsph {

// Term: the continuity equation (continuity above; WCSPH).
struct Continuity {
  static constexpr unsigned kOutputs = out::kDensityRate, kFactors = 0u;
  static constexpr bool kWallSources = true;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.arho += eq::continuity(q.mj(), q.du_dot_g());
  }
};

// Term: Molteni-Colagrossi density diffusion (density_diffusion above; WCSPH's delta-SPH),
// two_dhc = 2 delta h c0 (0: a zero term).
struct DensityDiffusion {
  static constexpr unsigned kOutputs = out::kDensityRate, kFactors = factor::kMRho;
  static constexpr bool kWallSources = true;
  double two_dhc = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.arho += eq::density_diffusion(two_dhc, q.d.rho - q.rhoj(), q.Fij, q.ir2, q.s.m_rho[q.j]);
  }
};

}  // namespace edacsph
