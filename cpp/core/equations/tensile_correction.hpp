// Monaghan's artificial pressure against the tensile instability (Monaghan 2000, J. Comput. Phys.
// 159, 290-311, "SPH without a tensile instability"; the factors 0.01 and 0.2 as PySPH uses them;
// equation numbers not checked):
//   du_i/dt += -sum_j m_j R_ij f_ij^n grad_i W_ij,   f_ij = W_ij / W(dp),  n = 4,
//   R_ij = R_i + R_j,   R_i = 0.01 p_i/rho_i^2 if p_i > 0, else 0.2 |p_i|/rho_i^2,
// with dp the initial particle spacing. The extra repulsion grows as particles come closer than
// dp, which is what stops them from pairing up where the pressure is negative.
#pragma once

#include <cmath>

#include "../sph/pair_term.hpp"

namespace edacsph::eq {

inline double tensile_R(double p, double rho) { return (p > 0.0 ? 0.01 * p : 0.2 * std::fabs(p)) / (rho * rho); }

// Returns the scalar s with contribution s * grad_i W_ij. f = W_ij / W(dp).
inline double tensile_correction(double mj, double Ri, double Rj, double f) {
  const double f2 = f * f;
  return -mj * (Ri + Rj) * f2 * f2;
}

}  // namespace edacsph::eq

namespace edacsph {

// Term: Monaghan's artificial pressure (tensile_correction above; WCSPH), inv_wdx = 1/W(dp).
struct TensileCorrection {
  static constexpr unsigned kOutputs = out::kGradW, kFactors = factor::kTensileR;
  static constexpr bool kWallSources = true;
  double inv_wdx = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.s += eq::tensile_correction(q.mj(), q.d.R, q.s.R[q.j], q.kern.W(q.r) * inv_wdx);
  }
};

}  // namespace edacsph
