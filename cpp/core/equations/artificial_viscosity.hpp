// Monaghan's artificial viscosity (Monaghan 1992, ARAA 30, 543-574; Monaghan 2005, Rep. Prog. Phys.
// 68; equation numbers not checked):
//   du_i/dt += -sum_j m_j Pi_ij grad_i W_ij,
//   Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij   if u_ij . x_ij < 0, else 0,
//   mu_ij = h u_ij . x_ij / (r^2 + eta2),  eta2 = 0.01 h^2,
//   cbar_ij = (c_i + c_j)/2, rhobar_ij = (rho_i + rho_j)/2.
// Only approaching pairs are damped; the pair term is symmetric, so momentum is conserved.
#pragma once

namespace edacsph::eq {

// Returns the scalar s with contribution s * grad_i W_ij, i.e. -m_j Pi_ij.
inline double monaghan_av(double mj, double alpha, double beta, double h, double uij_dot_xij, double r2, double eta2,
                          double cbar, double rhobar) {
  if (uij_dot_xij >= 0.0) return 0.0;
  const double mu = h * uij_dot_xij / (r2 + eta2);
  return -mj * (-alpha * cbar * mu + beta * mu * mu) / rhobar;
}

}  // namespace edacsph::eq
