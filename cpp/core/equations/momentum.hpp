// Pressure-gradient terms of the momentum equation. grad_i W_ij = F(r) x_ij (see Kernel::F).
// Each function returns the scalar s of the pair's contribution s * grad_i W_ij. The rate stages
// call them with per-particle factors (p/rho^2, 1/m_i, V^2) and per-pair reciprocals formed once,
// so that a pair costs no division by a particle's property.
#pragma once

#include "interparticle.hpp"

namespace edacsph::eq {

// Monaghan's symmetric form (Monaghan 1992, ARAA 30, eq. 3.3; Monaghan 2005, eq. 2.14):
//   du_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
// pr_i = p_i/rho_i^2, pr_j = p_j/rho_j^2.
inline double monaghan_pressure(double mj, double pri, double prj) { return -mj * (pri + prj); }

// Number-density form with the inter-particle averaged pressure (Hu & Adams 2006; Adami, Hu &
// Adams 2013, eq. 5; Ramachandran & Puri 2019, EDAC journal form):
//   du_i/dt = -(1/m_i) sum_j (V_i^2 + V_j^2) p~_ij grad_i W_ij,   p~_ij = (rho_j p_i + rho_i p_j)/(rho_i + rho_j)
// Xm = X_ij (ipa_volume_factor), irs = 1/(rho_i + rho_j). With transport velocity both pressures
// come shifted by the destination's neighbour average (p_i - p_avg,i, p_j - p_avg,i; Basa, Quinlan
// & Lastiwka 2009, as in the EDAC journal form).
inline double ipa_pressure(double Xm, double pi, double rhoi, double pj, double rhoj, double irs) {
  return -Xm * ((rhoj * pi + rhoi * pj) * irs);
}

}  // namespace edacsph::eq
