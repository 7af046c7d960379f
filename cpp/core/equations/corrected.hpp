// Consistent (kernel-gradient corrected) operators of the edac-c scheme.
//
// Bonet & Lok 1999 (Comput. Methods Appl. Mech. Engrg. 180, eq. 41): with the correction matrix
//   L_i = B_i^{-1},  B_i = sum_j V_j grad_i W_ij (x_j - x_i)^T = -sum_j V_j F(r) x_ij x_ij^T
// (grad_i W_ij = F(r) x_ij, x_ij = x_i - x_j; B_i is symmetric) the corrected gradient
// L_i grad_i W_ij differentiates every linear field exactly on any particle arrangement:
//   grad f_i ~ sum_j V_j (f_j - f_i) L_i grad_i W_ij.
// Negi & Ramachandran 2022 (Phys. Fluids 34; arXiv 2107.11859) use these difference forms for the
// pressure gradient and the velocity divergence to reach second-order convergence on periodic
// flows. L_i is found once per evaluation by a pre-pass (schemes/edac_c.hpp) and kept as the
// columns L00, L01, L11 (2D; 3D adds L02, L12, L22); the velocity gradient dudx.. as well.
#pragma once

#include <array>
#include <cmath>

#include "../sph/pair_term.hpp"
#include "momentum.hpp"
#include "viscosity.hpp"

namespace edacsph::eq {

// A symmetric D x D matrix by its upper triangle: a00, a01, a11, a02, a12, a22 (2D: the first three).
struct Sym3 {
  double a00 = 0.0, a01 = 0.0, a11 = 0.0, a02 = 0.0, a12 = 0.0, a22 = 0.0;
};

// B_i += -V_j F(r) x_ij x_ij^T (Bonet & Lok 1999, eq. 41; the sign makes B_i ~ I).
template <int D>
inline void add_correction_moment(Sym3& B, double Vj, double Fr, double x0, double x1, double x2) {
  const double c = -Vj * Fr;
  B.a00 += c * x0 * x0;
  B.a01 += c * x0 * x1;
  B.a11 += c * x1 * x1;
  if constexpr (D == 3) {
    B.a02 += c * x0 * x2;
    B.a12 += c * x1 * x2;
    B.a22 += c * x2 * x2;
  }
}

// L = B^{-1} (adjugate over determinant). A matrix too close to singular (|det| below 1e-6 of
// (trace/D)^D: a particle whose neighbours lie on a line or a plane) is not inverted: L = I, the
// uncorrected gradient. Returns whether B was inverted.
template <int D>
inline bool invert_correction(const Sym3& B, Sym3& L) {
  double det, tr;
  Sym3 A;
  if constexpr (D == 2) {
    det = B.a00 * B.a11 - B.a01 * B.a01;
    tr = 0.5 * (B.a00 + B.a11);
    A.a00 = B.a11, A.a01 = -B.a01, A.a11 = B.a00;
    tr = tr * tr;
  } else {
    A.a00 = B.a11 * B.a22 - B.a12 * B.a12;
    A.a01 = B.a02 * B.a12 - B.a01 * B.a22;
    A.a02 = B.a01 * B.a12 - B.a02 * B.a11;
    A.a11 = B.a00 * B.a22 - B.a02 * B.a02;
    A.a12 = B.a01 * B.a02 - B.a00 * B.a12;
    A.a22 = B.a00 * B.a11 - B.a01 * B.a01;
    det = B.a00 * A.a00 + B.a01 * A.a01 + B.a02 * A.a02;
    tr = (B.a00 + B.a11 + B.a22) / 3.0;
    tr = tr * tr * tr;
  }
  if (!(std::abs(det) > 1e-6 * std::abs(tr)) || !std::isfinite(det)) {
    L = Sym3{};
    L.a00 = L.a11 = L.a22 = 1.0;
    return false;
  }
  const double id = 1.0 / det;
  L.a00 = A.a00 * id, L.a01 = A.a01 * id, L.a11 = A.a11 * id;
  L.a02 = A.a02 * id, L.a12 = A.a12 * id, L.a22 = A.a22 * id;
  return true;
}

// The corrected kernel gradient L_i grad_i W_ij from grad_i W_ij = (g0, g1, g2) (g2 = 0 in 2D).
template <int D>
inline std::array<double, 3> corrected_gradient(const Sym3& L, double g0, double g1, double g2) {
  if constexpr (D == 2)
    return {L.a00 * g0 + L.a01 * g1, L.a01 * g0 + L.a11 * g1, 0.0};
  else
    return {L.a00 * g0 + L.a01 * g1 + L.a02 * g2, L.a01 * g0 + L.a11 * g1 + L.a12 * g2,
            L.a02 * g0 + L.a12 * g1 + L.a22 * g2};
}

// Pressure gradient, difference form (Negi & Ramachandran 2022, sec. III):
//   du_i/dt += -(1/rho_i) sum_j V_j (p_j - p_i) L_i grad_i W_ij;  returns the factor of L_i grad_i W_ij.
inline double corrected_pressure(double Vj, double inv_rhoi, double pj_minus_pi) {
  return -(Vj * inv_rhoi) * pj_minus_pi;
}

// -rho_i c^2 div u_i ~ rho_i c^2 sum_j V_j (u_i - u_j) . L_i grad_i W_ij (the difference form of
// the divergence, corrected), from rho_i c^2, V_j and u_ij . L_i grad_i W_ij.
inline double corrected_divergence(double rhoi_c2, double Vj, double uij_dot_Lg) { return rhoi_c2 * Vj * uij_dot_Lg; }

// Consistent viscous Laplacian: Morris's form less its first-order error (the part of u_i - u_j
// that is linear in x_ij, which cancels only on symmetric neighbourhoods), with the corrected
// velocity gradient G_i of the pre-pass (cf. Fatehi & Manzari 2011, Comput. Math. Appl. 61, eq. 31):
//   nu lap u_i ~ sum_j 2 nu V_j (u_i - u_j - G_i x_ij) Fij/(r^2 + eta2)
// exact for quadratic fields on neighbourhoods with isotropic second moments. Returns
// k = 2 nu V_j Fij/(r^2 + eta2), the factor of (u_i - u_j - G_i x_ij).
inline double consistent_viscosity(double nu, double Vj, double Fij, double ir2) { return 2.0 * nu * Vj * Fij * ir2; }

// Particle shifting (Sun, Colagrossi, Marrone, Antuono & Zhang 2017, Comput. Methods Appl. Mech.
// Engrg. 315, eq. 30): the weight of grad_i W_ij in the shift, 1 + R (W_ij / W(dx))^n (R = 0.2,
// n = 4: the tensile-instability part that keeps pairs from clumping).
inline double shift_weight(double Wij, double inv_Wdx, double R) {
  const double w = Wij * inv_Wdx;
  const double w2 = w * w;
  return 1.0 + R * (w2 * w2);
}

}  // namespace edacsph::eq

namespace edacsph {

// The correction matrix columns of a fluid array (L00, L01, L11[, L02, L12, L22]).
template <int D>
struct CorrectionColumns {
  const double *l00 = nullptr, *l01 = nullptr, *l11 = nullptr, *l02 = nullptr, *l12 = nullptr, *l22 = nullptr;
  EDACSPH_INLINE eq::Sym3 at(std::size_t i) const {
    eq::Sym3 L;
    L.a00 = l00[i], L.a01 = l01[i], L.a11 = l11[i];
    if constexpr (D == 3) L.a02 = l02[i], L.a12 = l12[i], L.a22 = l22[i];
    return L;
  }
};

// Term: the corrected difference-form pressure gradient (eq::corrected_pressure). Wall sources
// enter with their Adami pressure.
template <int D>
struct CorrectedPressure {
  static constexpr unsigned kOutputs = out::kRaw, kFactors = factor::kMRho | factor::kInvRho;
  static constexpr bool kWallSources = true, kPressureTerm = true;
  CorrectionColumns<D> L;

  // p_j - p_i cancels a uniform pressure in each pair, so the wall pairs are not the force on
  // the wall: that comes from Monaghan's symmetric form (pair_term.hpp).
  MonaghanPressure force_form() const { return {}; }

  struct State {
    eq::Sym3 L;
  };
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const { return {L.at(d.i)}; }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    const double c = eq::corrected_pressure(q.s.m_rho[q.j], q.d.inv_rho, q.pj() - q.d.p);
    const auto Lg = eq::corrected_gradient<D>(st.L, q.g0, q.g1, q.g2);
    e.raw0 += c * Lg[0];
    e.raw1 += c * Lg[1];
    if constexpr (D == 3) e.raw2 += c * Lg[2];
  }
};

// Term: -rho_i c_s^2 div u_i with the corrected gradient (eq::corrected_divergence). Wall sources
// enter with their prescribed velocity.
template <int D>
struct CorrectedDivergence {
  static constexpr unsigned kOutputs = out::kPressureRate, kFactors = factor::kMRho;
  static constexpr bool kWallSources = true;
  double c0 = 0.0;
  CorrectionColumns<D> L;

  struct State {
    eq::Sym3 L;
    double rhoi_c2;
  };
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const { return {L.at(d.i), d.rho * (c0 * c0)}; }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    const auto Lg = eq::corrected_gradient<D>(st.L, q.g0, q.g1, q.g2);
    double du_Lg = q.du0 * Lg[0] + q.du1 * Lg[1];
    if constexpr (D == 3) du_Lg += q.du2 * Lg[2];
    e.ap += eq::corrected_divergence(st.rhoi_c2, q.s.m_rho[q.j], du_Lg);
  }
};

// Term: the consistent viscous Laplacian (eq::consistent_viscosity), with the velocity gradient
// columns G_ab = du_a/dx_b of the pre-pass (dudx, dudy, dvdx, dvdy in 2D; row-major D x D).
// Wall sources enter with their ghost velocity (Adami 2012). nu = 0: a zero term.
template <int D>
struct ConsistentViscosity {
  static constexpr unsigned kOutputs = out::kVelocity | out::kRaw, kFactors = factor::kMRho;
  static constexpr bool kWallSources = true;
  double nu = 0.0;
  std::array<const double*, D * D> G{};

  // Less G_i x_ij, a wall pair carries only the curvature of the velocity, not the wall's shear:
  // the force on the wall comes from Morris's form of the same viscosity (pair_term.hpp).
  MorrisViscosity force_form() const { return {nu}; }

  struct State {
    std::array<double, 9> G;
  };
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const {
    State st{};
    for (int k = 0; k < D * D; ++k) st.G[k] = G[k][d.i];
    return st;
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    const double k = eq::consistent_viscosity(nu, q.s.m_rho[q.j], q.Fij, q.ir2);
    e.v += k;
    if constexpr (D == 2) {
      e.raw0 += -k * (st.G[0] * q.x0 + st.G[1] * q.x1);
      e.raw1 += -k * (st.G[2] * q.x0 + st.G[3] * q.x1);
    } else {
      e.raw0 += -k * (st.G[0] * q.x0 + st.G[1] * q.x1 + st.G[2] * q.x2);
      e.raw1 += -k * (st.G[3] * q.x0 + st.G[4] * q.x1 + st.G[5] * q.x2);
      e.raw2 += -k * (st.G[6] * q.x0 + st.G[7] * q.x1 + st.G[8] * q.x2);
    }
  }
};

}  // namespace edacsph
