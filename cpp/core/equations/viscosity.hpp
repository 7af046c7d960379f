// Laminar viscosity. Fij = x_ij . grad_i W_ij (negative), eta2 = 0.01 h^2 keeps r -> 0 finite.
#pragma once

namespace edacsph::eq {

// Morris, Fox & Zhu 1997 (J. Comput. Phys. 136, eq. 8):
//   du_i/dt += sum_j m_j (mu_i + mu_j)/(rho_i rho_j) Fij/(r^2 + eta2) u_ij,   mu = rho nu
// returns the factor multiplying u_ij.
inline double morris_viscosity(double mj, double rhoi, double rhoj, double nu, double Fij, double r2, double eta2) {
  return mj * (rhoi * nu + rhoj * nu) / (rhoi * rhoj) * Fij / (r2 + eta2);
}

// Inter-particle averaged form (Adami, Hu & Adams 2013, eq. 8; EDAC journal form):
//   du_i/dt += (1/m_i) sum_j (V_i^2 + V_j^2) eta~_ij Fij/(r^2 + eta2) u_ij,  eta~_ij = 2 mu_i mu_j/(mu_i + mu_j)
inline double ipa_viscosity(double mi, double Vi, double Vj, double rhoi, double rhoj, double nu, double Fij, double r2,
                            double eta2) {
  // Harmonic mean of mu = rho nu with one nu: 2 rho_i rho_j nu/(rho_i + rho_j) (finite for nu = 0).
  const double etaij = 2.0 * rhoi * rhoj * nu / (rhoi + rhoj);
  return (Vi * Vi + Vj * Vj) * etaij * Fij / (mi * (r2 + eta2));
}

}  // namespace edacsph::eq
