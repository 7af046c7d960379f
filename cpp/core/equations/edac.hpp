// The EDAC pressure evolution (Ramachandran & Puri 2019, Comput. Fluids 179, eqs. 9 and 18):
//   dp/dt = -rho c_s^2 div u + nu_edac lap p,   nu_edac = alpha h c_s / 8  (alpha = 0.5)
// discretised with grad_i W_ij = F(r) x_ij and Fij = x_ij . grad_i W_ij (negative):
#pragma once

namespace edacsph::eq {

// -rho_i c^2 div u_i  ~  sum_j (rho_i/rho_j) c^2 m_j u_ij . grad_i W_ij
inline double edac_divergence(double c2, double mj, double rhoi, double rhoj, double uij_dot_gradW) {
  return rhoi / rhoj * c2 * mj * uij_dot_gradW;
}

// Seed form of the diffusion (a Laplacian of p, Morris-style):
//   nu_edac lap p_i ~ sum_j 2 (m_j/rho_j) nu_edac (p_i - p_j) Fij/(r^2 + eta2)
inline double edac_diffusion_seed(double mj, double rhoj, double nu_e, double dp, double Fij, double r2, double eta2) {
  return 2.0 * mj / rhoj * nu_e * dp * Fij / (r2 + eta2);
}

// Journal form, inter-particle averaged:
//   sum_j (V_i^2 + V_j^2)/m_i eta~_ij (p_i - p_j) Fij/(r^2 + eta2), eta~_ij = 2 nu_edac rho_i rho_j/(rho_i + rho_j)
inline double edac_diffusion_ipa(double mi, double Vi, double Vj, double rhoi, double rhoj, double nu_e, double dp,
                                 double Fij, double r2, double eta2) {
  const double etaij = 2.0 * nu_e * rhoi * rhoj / (rhoi + rhoj);
  return (Vi * Vi + Vj * Vj) / mi * etaij * dp * Fij / (r2 + eta2);
}

}  // namespace edacsph::eq
