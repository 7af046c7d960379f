// Monaghan's artificial viscosity (Monaghan 1992, ARAA 30, 543-574; Monaghan 2005, Rep. Prog. Phys.
// 68; equation numbers not checked):
//   du_i/dt += -sum_j m_j Pi_ij grad_i W_ij,
//   Pi_ij = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij   if u_ij . x_ij < 0, else 0,
//   mu_ij = h u_ij . x_ij / (r^2 + eta2),  eta2 = 0.01 h^2,
//   cbar_ij = (c_i + c_j)/2, rhobar_ij = (rho_i + rho_j)/2.
// Only approaching pairs are damped; the pair term is symmetric, so momentum is conserved.
#pragma once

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
