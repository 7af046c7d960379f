// Transport-velocity terms (Adami, Hu & Adams 2013, J. Comput. Phys. 241).
// Particles are advected with a transport velocity u^ = u + dt (background-pressure acceleration);
// the momentum equation gains the divergence of the artificial stress A = rho u (x) (u^ - u) (eq. 4).
// Xm = (V_i^2 + V_j^2)/m_i (interparticle.hpp).
#pragma once

#include "interparticle.hpp"

namespace edacsph::eq {

// Background-pressure acceleration (eq. 13): du^/dt|_b = -(p_b/m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij;
// returns the scalar s of the contribution s * grad_i W_ij.
inline double background_pressure(double pb, double Xm) { return -pb * Xm; }

// Component a of the artificial stress term (eq. 6), (1/m_i) sum_j (V_i^2 + V_j^2) (A_i + A_j)/2 . grad_i W_ij,
// from Xm, row a of A_i + A_j (S_b = (A_i + A_j)_ab) and grad_i W_ij (the third entries unused in
// 2D). Scalars rather than matrices: a matrix read in the pair loop stops GCC from vectorising it.
template <int D>
inline double artificial_stress_term(double Xm, double S0, double S1, double S2, double g0, double g1, double g2) {
  const double c = 0.5 * Xm;
  if constexpr (D == 2) {
    (void)S2, (void)g2;
    return c * (S0 * g0 + S1 * g1);
  } else {
    return c * (S0 * g0 + S1 * g1 + S2 * g2);
  }
}

}  // namespace edacsph::eq
