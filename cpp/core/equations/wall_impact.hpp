// Walls at impacts: what a fluid particle approaching a wall sees of it, beyond Adami's
// extrapolated pressure and ghost velocity (wall_adami.hpp). n_w is the unit wall normal, pointing
// into the wall (the gradient of the wall's own kernel sum, System::wall_normals), u_w the wall's
// prescribed velocity and U = (u_i - u_w) . n_w the speed at which fluid particle i approaches it.
//
//  - Acoustic (impedance) wall pressure: a rigid wall is the linearised Riemann problem between
//    the fluid's state and its mirror image (u_R . n = -u_L . n, p_R = p_L), whose interface
//    pressure is p* = p + rho c U (Toro 2009, ch. 4, acoustic approximation; the wall boundary of
//    Zhang, Hu & Adams 2017, J. Comput. Phys. 335, 605-620, with the fluid side's state). Only an
//    approach (U > 0) raises it:
//        p*_iw = p_w + k rho_i c0 max(0, U),      k = wall_impedance (1: acoustic)
//    and it enters the fluid-wall pressure term as p_w does (momentum only: the wall's pressure in
//    the EDAC diffusion stays Adami's).
//  - Mirrored normal velocity in the EDAC divergence: the wall's velocity there has Adami's ghost
//    normal component, u_d = u_w + m ((u_g - u_w) . n_w) n_w (m = wall_mirror, 0 or 1), so that
//    the wall's share of div u sees the approach of the fluid and of its mirror image (about
//    twice the fluid's normal velocity) rather than that of the fluid alone.
#pragma once

#include <algorithm>

#include "../sph/pair_term.hpp"
#include "edac.hpp"
#include "momentum.hpp"

namespace edacsph::eq {

// k rho_i c0 max(0, U): the acoustic pressure of an approach at normal speed U.
inline double acoustic_wall_pressure(double k_rho_c, double U) { return k_rho_c * std::max(U, 0.0); }

}  // namespace edacsph::eq

namespace edacsph {

// (u_i - u_w) . n_w of a wall pair (2D or 3D).
template <class Q>
EDACSPH_INLINE double approach_speed(const Q& q) {
  const double un = q.du0 * q.s.n[0][q.j] + q.du1 * q.s.n[1][q.j];
  if constexpr (Q::dim == 3) return un + q.du2 * q.s.n[Q::dim - 1][q.j];
  return un;
}

// Term: the number-density pressure gradient (IpaPressure, equations/momentum.hpp) with the wall
// source's pressure raised by the acoustic wall pressure, p*_iw = p_w + acoustic_wall_pressure:
//   du_i/dt += -(V_i^2 + V_w^2)/m_i (rho_w p_i + rho_i p*_iw)/(rho_i + rho_w) grad_i W_iw.
// One term rather than IpaPressure and a second wall term, so the pair's pressure factors are
// formed once. wall_pushes_only as for IpaPressure.
struct IpaPressureImpact {
  static constexpr unsigned kOutputs = out::kGradW, kFactors = factor::kV2 | factor::kWallNormal;
  static constexpr bool kWallSources = true;
  bool wall_pushes_only = false;
  double k = 0.0, c0 = 0.0;

  struct State {
    double pi, pi_wall, krc;
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const {
    return {d.p, wall_pushes_only ? std::max(d.p, 0.0) : d.p, k * d.rho * c0};
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    if constexpr (Q::fluid) {
      e.s += eq::ipa_pressure(q.volume_factor(), st.pi, q.d.rho, q.pj(), q.rhoj(), q.inv_rho_sum());
    } else {
      const double pw = q.pj() + eq::acoustic_wall_pressure(st.krc, approach_speed(q));
      e.s += eq::ipa_pressure(q.volume_factor(), st.pi_wall, q.d.rho, pw, q.rhoj(), q.inv_rho_sum());
    }
  }
};

// Term: Monaghan's symmetric pressure gradient (MonaghanPressure) with the same wall pressure:
//   du_i/dt += -m_w (p_i/rho_i^2 + p*_iw/rho_w^2) grad_i W_iw.
struct MonaghanPressureImpact {
  static constexpr unsigned kOutputs = out::kGradW, kFactors = factor::kInvRho | factor::kPRho2 | factor::kWallNormal;
  static constexpr bool kWallSources = true;
  bool wall_pushes_only = false;
  double k = 0.0, c0 = 0.0;

  struct State {
    double pr, pr_wall, krc;
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const {
    const double prw = wall_pushes_only ? std::max(d.p, 0.0) * d.inv_rho * d.inv_rho : d.p_rho2;
    return {d.p_rho2, prw, k * d.rho * c0};
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    if constexpr (Q::fluid) {
      e.s += eq::monaghan_pressure(q.mj(), st.pr, q.s.p_rho2[q.j]);
    } else {
      const double ir = q.s.inv_rho[q.j];
      const double dp = eq::acoustic_wall_pressure(st.krc, approach_speed(q));
      e.s += eq::monaghan_pressure(q.mj(), st.pr_wall, q.s.p_rho2[q.j] + dp * ir * ir);
    }
  }
};

// Term: -rho_i c_s^2 div u_i as EdacDivergence, with the wall's velocity in it u_d above:
//   u_i - u_d = du - m ((du - dv) . n_w) n_w     (du = u_i - u_w, dv = u_i - u_g).
struct EdacDivergenceMirrored {
  static constexpr unsigned kOutputs = out::kPressureRate, kFactors = factor::kMRho | factor::kWallNormal;
  static constexpr bool kWallSources = true;
  double c0 = 0.0, mirror = 0.0;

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
    if constexpr (Q::fluid) {
      e.ap += eq::edac_divergence(st.rhoi_c2, q.s.m_rho[q.j], q.du_dot_g());
    } else {
      const double n0 = q.s.n[0][q.j], n1 = q.s.n[1][q.j], n2 = Q::dim == 3 ? q.s.n[Q::dim - 1][q.j] : 0.0;
      const double gn = q.g0 * n0 + q.g1 * n1 + (Q::dim == 3 ? q.g2 * n2 : 0.0);
      const double dn = (q.du0 - q.dv0) * n0 + (q.du1 - q.dv1) * n1 + (Q::dim == 3 ? (q.du2 - q.dv2) * n2 : 0.0);
      e.ap += eq::edac_divergence(st.rhoi_c2, q.s.m_rho[q.j], q.du_dot_g() - mirror * dn * gn);
    }
  }
};

}  // namespace edacsph
