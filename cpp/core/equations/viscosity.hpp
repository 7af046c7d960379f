// Laminar viscosity. Fij = x_ij . grad_i W_ij (negative), ir2 = 1/(r^2 + eta2) with eta2 = 0.01 h^2
// (keeps r -> 0 finite). Each function returns the factor multiplying u_ij = u_i - u_j.
#pragma once

#include "../sph/pair_term.hpp"
#include "interparticle.hpp"

namespace edacsph::eq {

// Morris, Fox & Zhu 1997 (J. Comput. Phys. 136, eq. 8):
//   du_i/dt += sum_j m_j (mu_i + mu_j)/(rho_i rho_j) Fij/(r^2 + eta2) u_ij,   mu = rho nu
// with the reciprocals 1/rho_i, 1/rho_j given.
inline double morris_viscosity(double mj, double nu, double rhoi, double rhoj, double inv_rhoi, double inv_rhoj,
                               double Fij, double ir2) {
  return mj * nu * (rhoi + rhoj) * (inv_rhoi * inv_rhoj) * Fij * ir2;
}

// Inter-particle averaged form (Adami, Hu & Adams 2013, eq. 8; EDAC journal form):
//   du_i/dt += (1/m_i) sum_j (V_i^2 + V_j^2) eta~_ij Fij/(r^2 + eta2) u_ij,  eta~_ij = 2 mu_i mu_j/(mu_i + mu_j)
// Xm = (V_i^2 + V_j^2)/m_i (ipa_volume_factor), etaij = eta~_ij (ipa_coefficient with k = nu).
inline double ipa_viscosity(double Xm, double etaij, double Fij, double ir2) { return Xm * etaij * Fij * ir2; }

}  // namespace edacsph::eq

namespace edacsph {

// Term: Morris laminar viscosity (morris_viscosity above; EDAC seed form, WCSPH). nu = 0: a zero term.
struct MorrisViscosity {
  static constexpr unsigned kOutputs = out::kVelocity, kFactors = factor::kInvRho;
  static constexpr bool kWallSources = true;
  double nu = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.v += eq::morris_viscosity(q.mj(), nu, q.d.rho, q.rhoj(), q.d.inv_rho, q.s.inv_rho[q.j], q.Fij, q.ir2);
  }
};

// Term: inter-particle averaged laminar viscosity (ipa_viscosity above; EDAC journal form,
// EDAC-TV, TVF), eta~_ij = 2 nu rho_i rho_j/(rho_i + rho_j).
struct IpaViscosity {
  static constexpr unsigned kOutputs = out::kVelocity, kFactors = factor::kV2;
  static constexpr bool kWallSources = true;
  double nu = 0.0;

  template <int D>
  EDACSPH_INLINE TwoKRho begin(const Dest<D>& d, const RowContext<D>&) const {
    return two_k_rho(nu, d);
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const TwoKRho& st, Entry& e) const {
    e.v += eq::ipa_viscosity(q.volume_factor(), q.ipa_average(st.v), q.Fij, q.ir2);
  }
};

}  // namespace edacsph
