// The EDAC pressure evolution (Ramachandran & Puri 2019, Comput. Fluids 179, eqs. 9 and 18):
//   dp/dt = -rho c_s^2 div u + nu_edac lap p,   nu_edac = alpha h c_s / 8  (alpha = 0.5)
// discretised with grad_i W_ij = F(r) x_ij, Fij = x_ij . grad_i W_ij (negative) and
// ir2 = 1/(r^2 + eta2).
#pragma once

#include "../sph/pair_term.hpp"
#include "interparticle.hpp"

namespace edacsph::eq {

// -rho_i c^2 div u_i  ~  sum_j (rho_i/rho_j) c^2 m_j u_ij . grad_i W_ij, from rho_i c^2 and m_j/rho_j.
inline double edac_divergence(double rhoi_c2, double mj_rhoj, double uij_dot_gradW) {
  return rhoi_c2 * mj_rhoj * uij_dot_gradW;
}

// Seed form of the diffusion (a Laplacian of p, Morris-style), dp = p_i - p_j:
//   nu_edac lap p_i ~ sum_j 2 (m_j/rho_j) nu_edac (p_i - p_j) Fij/(r^2 + eta2)
inline double edac_diffusion_seed(double mj_rhoj, double nu_e, double dp, double Fij, double ir2) {
  return 2.0 * mj_rhoj * nu_e * dp * Fij * ir2;
}

// Journal form, inter-particle averaged:
//   sum_j (V_i^2 + V_j^2)/m_i eta~_ij (p_i - p_j) Fij/(r^2 + eta2), eta~_ij = 2 nu_edac rho_i rho_j/(rho_i + rho_j)
// Xm = (V_i^2 + V_j^2)/m_i (ipa_volume_factor), etaij = eta~_ij (ipa_coefficient with k = nu_edac).
inline double edac_diffusion_ipa(double Xm, double etaij, double dp, double Fij, double ir2) {
  return Xm * etaij * dp * Fij * ir2;
}

}  // namespace edacsph::eq

namespace edacsph {

// Term: -rho_i c_s^2 div u_i (edac_divergence above; every EDAC form).
struct EdacDivergence {
  static constexpr unsigned kOutputs = out::kPressureRate, kFactors = factor::kMRho;
  static constexpr bool kWallSources = true;
  double c0 = 0.0;

  struct State {
    double rhoi_c2;
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const {
    const double c2 = c0 * c0;
    return {d.rho * c2};
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    e.ap += eq::edac_divergence(st.rhoi_c2, q.s.m_rho[q.j], q.du_dot_g());
  }
};

// Term: the seed form's pressure diffusion (edac_diffusion_seed above), nu_edac = alpha h c_s/8.
struct EdacDiffusionSeed {
  static constexpr unsigned kOutputs = out::kPressureRate, kFactors = factor::kMRho;
  static constexpr bool kWallSources = true;
  double nu_edac = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.ap += eq::edac_diffusion_seed(q.s.m_rho[q.j], nu_edac, q.d.p - q.pj(), q.Fij, q.ir2);
  }
};

// Term: the journal form's inter-particle averaged pressure diffusion (edac_diffusion_ipa above).
struct EdacDiffusionIpa {
  static constexpr unsigned kOutputs = out::kPressureRate, kFactors = factor::kV2;
  static constexpr bool kWallSources = true;
  double nu_edac = 0.0;

  template <int D>
  EDACSPH_INLINE TwoKRho begin(const Dest<D>& d, const RowContext<D>&) const {
    return two_k_rho(nu_edac, d);
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const TwoKRho& st, Entry& e) const {
    e.ap += eq::edac_diffusion_ipa(q.volume_factor(), q.ipa_average(st.v), q.d.p - q.pj(), q.Fij, q.ir2);
  }
};

}  // namespace edacsph
