// Pressure-gradient terms of the momentum equation. grad_i W_ij = F(r) x_ij (see Kernel::F).
#pragma once

#include "../types.hpp"

namespace edacsph::eq {

// Monaghan's symmetric form (Monaghan 1992, ARAA 30, eq. 3.3; Monaghan 2005, eq. 2.14):
//   du_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
// returns the scalar s with contribution s * grad_i W_ij.
inline double monaghan_pressure(double mj, double pi, double rhoi, double pj, double rhoj) {
  return -mj * (pi / (rhoi * rhoi) + pj / (rhoj * rhoj));
}

// Number-density form with the inter-particle averaged pressure (Hu & Adams 2006; Adami, Hu &
// Adams 2013, eq. 5; Ramachandran & Puri 2019, EDAC journal form):
//   du_i/dt = -(1/m_i) sum_j (V_i^2 + V_j^2) p~_ij grad_i W_ij,   p~_ij = (rho_j p_i + rho_i p_j)/(rho_i + rho_j)
inline double ipa_pressure(double mi, double Vi, double Vj, double pi, double rhoi, double pj, double rhoj) {
  const double pij = (rhoj * pi + rhoi * pj) / (rhoi + rhoj);
  return -(Vi * Vi + Vj * Vj) * pij / mi;
}

}  // namespace edacsph::eq
