// Pressure-gradient terms of the momentum equation. grad_i W_ij = F(r) x_ij (see Kernel::F).
// Each function returns the scalar s of the pair's contribution s * grad_i W_ij. The rate stages
// call them with per-particle factors (p/rho^2, 1/m_i, V^2) and per-pair reciprocals formed once,
// so that a pair costs no division by a particle's property.
#pragma once

#include <algorithm>

#include "../sph/pair_term.hpp"
#include "interparticle.hpp"

namespace edacsph::eq {

// Monaghan's symmetric form (Monaghan 1992, ARAA 30, eq. 3.3; Monaghan 2005, eq. 2.14):
//   du_i/dt = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
// pr_i = p_i/rho_i^2, pr_j = p_j/rho_j^2.
inline double monaghan_pressure(double mj, double pri, double prj) { return -mj * (pri + prj); }

// Number-density form with the inter-particle averaged pressure (Hu & Adams 2006; Adami, Hu &
// Adams 2013, eq. 5; Ramachandran & Puri 2019, EDAC journal form):
//   du_i/dt = -(1/m_i) sum_j (V_i^2 + V_j^2) p~_ij grad_i W_ij,   p~_ij = (rho_j p_i + rho_i p_j)/(rho_i + rho_j)
// Xm = X_ij (ipa_volume_factor), irs = 1/(rho_i + rho_j). With transport velocity both pressures
// come shifted by the destination's neighbour average (p_i - p_avg,i, p_j - p_avg,i; Basa, Quinlan
// & Lastiwka 2009, as in the EDAC journal form).
inline double ipa_pressure(double Xm, double pi, double rhoi, double pj, double rhoj, double irs) {
  return -Xm * ((rhoj * pi + rhoi * pj) * irs);
}

}  // namespace edacsph::eq

namespace edacsph {

// p_avg_i = unweighted mean of p_j over every neighbour within the support, self and walls included
// (Ramachandran & Puri 2019, section 3.2; fluid row rf, wall row rw; summed in LaneSums' order;
// buf: room for either padded row).
inline double average_pressure_of(const PaddedRow& rf, const PaddedRow& rw, const double* p, const double* pw,
                                  double* buf) {
  LaneSums<1> s;
  add_gathered(s, rf, p, buf);
  add_gathered(s, rw, pw, buf);
  const std::size_t cnt = rf.n + rw.n;
  return cnt > 0 ? s.total(0) / static_cast<double>(cnt) : 0.0;
}

// Term: Monaghan's symmetric pressure gradient (monaghan_pressure above; EDAC seed form, WCSPH).
// wall_pushes_only: in fluid-wall pairs the fluid's own negative pressure counts as zero (with
// clamped wall pressure at a free surface, a wall then only pushes).
struct MonaghanPressure {
  static constexpr unsigned kOutputs = out::kGradW, kFactors = factor::kInvRho | factor::kPRho2;
  static constexpr bool kWallSources = true;
  bool wall_pushes_only = false;

  struct State {
    double pr, pr_wall;  // p_i/rho_i^2 against fluid and wall sources
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>&) const {
    if (!wall_pushes_only) return {d.p_rho2, d.p_rho2};
    return {d.p_rho2, std::max(d.p, 0.0) * d.inv_rho * d.inv_rho};
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    e.s += eq::monaghan_pressure(q.mj(), Q::fluid ? st.pr : st.pr_wall, q.s.p_rho2[q.j]);
  }
};

// Term: the number-density pressure gradient with the inter-particle averaged pressure
// (ipa_pressure above; EDAC journal form, EDAC-TV, TVF). SHIFT: both pressures minus the
// destination's neighbour average p_avg,i (average_pressure_of; EDAC-TV), which is kept in `pavg`.
// wall_pushes_only as for MonaghanPressure.
template <bool SHIFT>
struct IpaPressureTerm {
  static constexpr unsigned kOutputs = out::kGradW, kFactors = factor::kV2;
  static constexpr bool kWallSources = true;
  bool wall_pushes_only = false;
  double* pavg = nullptr;  // SHIFT: p_avg of every fluid particle (written)

  struct State {
    double pi, pi_wall, pa;
  };
  template <int D>
  EDACSPH_INLINE State begin(const Dest<D>& d, const RowContext<D>& c) const {
    double pa = 0.0;
    if constexpr (SHIFT) pa = pavg[d.i] = average_pressure_of(c.rf, c.rw, c.fluid.p, c.wall.p, c.buf);
    const double pw = wall_pushes_only ? std::max(d.p, 0.0) : d.p;
    return {SHIFT ? d.p - pa : d.p, SHIFT ? pw - pa : pw, pa};
  }
  // The shifted pressures cancel a uniform pressure in each pair, so their wall pairs are not the
  // force on the wall: that comes from the unshifted form (pair_term.hpp).
  auto force_form() const {
    if constexpr (SHIFT)
      return IpaPressureTerm<false>{wall_pushes_only, nullptr};
    else
      return *this;
  }
  template <class Q>
  EDACSPH_INLINE void pair(const Q& q, const State& st, Entry& e) const {
    const double pj = SHIFT ? q.pj() - st.pa : q.pj();
    e.s += eq::ipa_pressure(q.volume_factor(), Q::fluid ? st.pi : st.pi_wall, q.d.rho, pj, q.rhoj(), q.inv_rho_sum());
  }
};
using IpaPressure = IpaPressureTerm<false>;
using IpaPressureShifted = IpaPressureTerm<true>;

}  // namespace edacsph
