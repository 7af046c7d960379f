// Per-source factors of the row-wise rate stages (EDAC, WCSPH), once per particle rather than once
// per pair, so that a pair's terms need no division by a source's density.
#pragma once

#include "../sph/system.hpp"

namespace edacsph {

// 1/rho_j, m_j/rho_j, p_j/rho_j^2 and one value x_j of the scheme's own, in work arrays
// first_work .. first_work + 3 of the system.
struct SourceFactors {
  const double *inv_rho = nullptr, *m_rho = nullptr, *p_rho2 = nullptr, *x = nullptr;
};

// For the n particles of a (fluid or wall); extra(j) gives x_j. Call outside parallel code.
template <int D, class Extra>
SourceFactors source_factors(System<D>& sys, std::size_t first_work, const ParticleArray<D>& a, std::size_t n,
                             const Extra& extra) {
  double* ir = sys.work(first_work, n).data();
  double* mr = sys.work(first_work + 1, n).data();
  double* pr = sys.work(first_work + 2, n).data();
  double* x = sys.work(first_work + 3, n).data();
  if (n > 0) {
    const double* m = a.data("m");
    const double* rho = a.data("rho");
    const double* p = a.data("p");
    for_each_particle(n, [&](std::size_t j) {
      ir[j] = 1.0 / rho[j];
      mr[j] = m[j] * ir[j];
      pr[j] = p[j] * ir[j] * ir[j];
      x[j] = extra(j);
    });
  }
  return {ir, mr, pr, x};
}

}  // namespace edacsph
