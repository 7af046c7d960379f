// Transport-velocity terms (Adami, Hu & Adams 2013, J. Comput. Phys. 241).
// Particles are advected with a transport velocity u^ = u + dt (background-pressure acceleration);
// the momentum equation gains the artificial stress A = rho u (x) (u^ - u).
#pragma once

#include "../types.hpp"

namespace edacsph::eq {

// Background-pressure acceleration (eq. 13): du^/dt|_b = -(p_b/m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij
// returns the scalar s with contribution s * grad_i W_ij.
inline double background_pressure(double pb, double mi, double Vi, double Vj) { return -pb * (Vi * Vi + Vj * Vj) / mi; }

// Artificial stress tensor A = rho u (x) (u^ - u) (eq. 4).
template <int D>
inline Mat<D> artificial_stress(double rho, const Vec<D>& u, const Vec<D>& uhat) {
  return rho * u * (uhat - u).transpose();
}

// Its divergence term (eq. 6): (1/m_i) sum_j (V_i^2 + V_j^2) (A_i + A_j)/2 . grad_i W_ij
template <int D>
inline Vec<D> artificial_stress_term(double mi, double Vi, double Vj, const Mat<D>& Ai, const Mat<D>& Aj,
                                     const Vec<D>& gradW) {
  return (Vi * Vi + Vj * Vj) / mi * 0.5 * ((Ai + Aj) * gradW);
}

// Pressure with the local average subtracted (Basa, Quinlan & Lastiwka 2009 correction, as in the
// EDAC journal form with transport velocity): both p_i and p_j are shifted by the destination's p_avg.
inline double ipa_pressure_shifted(double mi, double Vi, double Vj, double pi, double rhoi, double pj, double rhoj,
                                   double pavg_i) {
  const double pij = (rhoj * (pi - pavg_i) + rhoi * (pj - pavg_i)) / (rhoi + rhoj);
  return -(Vi * Vi + Vj * Vj) * pij / mi;
}

}  // namespace edacsph::eq
