// Transport-velocity terms (Adami, Hu & Adams 2013, J. Comput. Phys. 241).
// Particles are advected with a transport velocity u^ = u + dt (background-pressure acceleration);
// the momentum equation gains the divergence of the artificial stress A = rho u (x) (u^ - u) (eq. 4).
// Xm = (V_i^2 + V_j^2)/m_i (interparticle.hpp).
#pragma once

#include "../sph/pair_term.hpp"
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

// The corrected transport-velocity terms (Adepu & Ramachandran 2021, arXiv 2106.00756, the
// "corrected TVF"): moved with u^ rather than u, a particle sees d~/dt = d/dt + (u^ - u) . grad, so
// the pressure equation gains (u^ - u) . grad p and the momentum equation, besides the divergence
// of A = rho u (x) (u^ - u) (artificial_stress_term), the term -u div(u^ - u); with both, momentum
// gains ((u^ - u) . grad) u, the advection the transport velocity adds. Both in difference form,
// exact for a uniform field on any particle arrangement:
//   (u^_i - u_i) . grad p_i    ~  (u^_i - u_i) . sum_j (m_j/rho_j) (p_j - p_i) grad_i W_ij
//   -u_i div(u^ - u)_i         ~  -u_i sum_j (m_j/rho_j) ((u^ - u)_j - (u^ - u)_i) . grad_i W_ij
// One pair's part of the first, from m_j/rho_j, p_j - p_i and (u^_i - u_i) . grad_i W_ij:
inline double tv_pressure_advection(double mj_rhoj, double pji, double wi_dot_g) { return mj_rhoj * pji * wi_dot_g; }

// One pair's part of the second, the scalar c of the contribution -c u_i, from m_j/rho_j and
// ((u^ - u)_j - (u^ - u)_i) . grad_i W_ij.
inline double tv_divergence(double mj_rhoj, double wji_dot_g) { return mj_rhoj * wji_dot_g; }

}  // namespace edacsph::eq

namespace edacsph {

// Term: the background-pressure acceleration of the transport velocity (background_pressure above).
// pb = 0: a zero term.
struct BackgroundPressure {
  static constexpr unsigned kOutputs = out::kTransport, kFactors = factor::kV2;
  static constexpr bool kWallSources = true;
  double pb = 0.0;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, Entry& e) const {
    e.b += eq::background_pressure(pb, q.volume_factor());
  }
};

// Term: the artificial stress (artificial_stress_term above), 0.5 X_ij (A_i + A_j) . grad_i W_ij
// with A = rho u (x) (uhat - u), over fluid sources (a wall has no transport velocity).
struct ArtificialStress {
  static constexpr unsigned kOutputs = out::kRaw, kFactors = factor::kV2 | factor::kUhat;
  static constexpr bool kWallSources = false;

  // A_i as scalars (a matrix read in the pair loop stops GCC from vectorising it); the third row
  // and column unused in 2D
  struct State {
    double A00, A01, A02, A10, A11, A12, A20, A21, A22;
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>& c) const {
    const std::size_t i = d.i;
    const double ru0 = d.rho * d.u0, ru1 = d.rho * d.u1, ru2 = d.rho * d.u2;
    const double w0 = c.fluid.uhat[0][i] - d.u0, w1 = c.fluid.uhat[1][i] - d.u1, w2 = c.fluid.uhat[D - 1][i] - d.u2;
    return {ru0 * w0, ru0 * w1, ru0 * w2, ru1 * w0, ru1 * w1, ru1 * w2, ru2 * w0, ru2 * w1, ru2 * w2};
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& A, Entry& e) const {
    constexpr int D = Q::dim;
    const std::size_t j = q.j;
    const double Xm = q.volume_factor(), rhoj = q.rhoj();
    const double uj0 = q.s.u[0][j], uj1 = q.s.u[1][j], uj2 = q.s.u[D - 1][j];
    const double ru0 = rhoj * uj0, ru1 = rhoj * uj1, ru2 = rhoj * uj2;
    const double w0 = q.s.uhat[0][j] - uj0, w1 = q.s.uhat[1][j] - uj1, w2 = q.s.uhat[D - 1][j] - uj2;
    e.raw0 += eq::artificial_stress_term<D>(Xm, A.A00 + ru0 * w0, A.A01 + ru0 * w1, A.A02 + ru0 * w2, q.g0, q.g1, q.g2);
    e.raw1 += eq::artificial_stress_term<D>(Xm, A.A10 + ru1 * w0, A.A11 + ru1 * w1, A.A12 + ru1 * w2, q.g0, q.g1, q.g2);
    if constexpr (D == 3)
      e.raw2 +=
          eq::artificial_stress_term<D>(Xm, A.A20 + ru2 * w0, A.A21 + ru2 * w1, A.A22 + ru2 * w2, q.g0, q.g1, q.g2);
    (void)ru2, (void)w2;
  }
};

// The destination's u^_i - u_i, the State of the terms in u^ - u below.
struct TransportDifference {
  struct State {
    double w0, w1, w2;  // u^_i - u_i (w2 unused in 2D)
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>& c) const {
    const std::size_t i = d.i;
    return {c.fluid.uhat[0][i] - d.u0, c.fluid.uhat[1][i] - d.u1, c.fluid.uhat[D - 1][i] - d.u2};
  }
};

// Term: (u^_i - u_i) . grad p_i in dp_i/dt (tv_pressure_advection above), over fluid and wall
// sources (a wall's Adami pressure completes the gradient at a wall).
struct TvPressureAdvection : TransportDifference {
  static constexpr unsigned kOutputs = out::kPressureRate, kFactors = factor::kMRho | factor::kUhat;
  static constexpr bool kWallSources = true;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    const double wg = Q::dim == 3 ? st.w0 * q.g0 + st.w1 * q.g1 + st.w2 * q.g2 : st.w0 * q.g0 + st.w1 * q.g1;
    e.ap += eq::tv_pressure_advection(q.s.m_rho[q.j], q.pj() - q.d.p, wg);
  }
};

// Term: -u_i div(u^ - u)_i in du_i/dt (tv_divergence above), over fluid sources (a wall has no
// transport velocity), as ArtificialStress.
struct TvDivergenceCorrection : TransportDifference {
  static constexpr unsigned kOutputs = out::kRaw, kFactors = factor::kMRho | factor::kUhat;
  static constexpr bool kWallSources = false;

  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    constexpr int D = Q::dim;
    const std::size_t j = q.j;
    const double w0 = q.s.uhat[0][j] - q.s.u[0][j] - st.w0, w1 = q.s.uhat[1][j] - q.s.u[1][j] - st.w1;
    const double w2 = q.s.uhat[D - 1][j] - q.s.u[D - 1][j] - st.w2;
    const double wg = D == 3 ? w0 * q.g0 + w1 * q.g1 + w2 * q.g2 : w0 * q.g0 + w1 * q.g1;
    const double c = eq::tv_divergence(q.s.m_rho[j], wg);
    e.raw0 += -c * q.d.u0;
    e.raw1 += -c * q.d.u1;
    if constexpr (D == 3) e.raw2 += -c * q.d.u2;
  }
};

}  // namespace edacsph
