// EDAC rates for the fluid: momentum (pressure gradient, laminar viscosity, body force) and the
// pressure evolution, fused in one gather over fluid and wall neighbours.
//
// Two forms (Ramachandran & Puri):
//  - seed:    rho = rho0 held constant; Monaghan's symmetric pressure gradient; Morris viscosity;
//             dp/dt = sum_j m_j c^2 u_ij . grad W + sum_j 2 (m_j/rho_j) nu_e (p_i - p_j) Fij/(r^2 + eta2)
//  - journal: volumes V = 1/sigma from number density, rho = m sigma as a weight; inter-particle
//             averaged pressure gradient and viscosity; the same pressure rate with rho_i/rho_j and
//             an inter-particle averaged diffusion.
// Wall neighbours enter with their Adami pressure, their prescribed velocity in the divergence and
// their ghost velocity in the viscous term.
#pragma once

#include <algorithm>

#include "../equations/artificial_viscosity.hpp"
#include "../equations/edac.hpp"
#include "../equations/interparticle.hpp"
#include "../equations/momentum.hpp"
#include "../equations/viscosity.hpp"
#include "../sph/system.hpp"
#include "source_factors.hpp"

namespace edacsph {

template <int D>
struct EdacParams {
  double c0 = 10.0;      // artificial sound speed c_s
  double nu = 0.0;       // kinematic viscosity (momentum)
  double nu_edac = 0.0;  // pressure diffusivity alpha h c_s / 8
  double eta2 = 0.0;     // 0.01 h^2
  bool journal = true;   // journal (number-density, averaged) or seed (Monaghan, constant rho) form
  Vec<D> g = Vec<D>::Zero();
  double h = 0.0;         // smoothing length (artificial viscosity)
  double alpha_av = 0.0;  // Monaghan artificial viscosity in the momentum equation (0 = off)
  // With clamped wall pressure (free surfaces) a wall only pushes: in fluid-wall pressure terms the
  // fluid's own negative pressure is taken as zero too, else it pulls the particle into the wall.
  bool wall_pushes_only = false;
};

// One form (journal or seed) with or without artificial viscosity, row by row: every entry's terms
// in one vectorised loop (row_simd), then the sums (LaneSums), as tv_rates does.
template <bool JOURNAL, bool AV, int D, class K>
void edac_rates_rows(System<D>& sys, const K& kern, const EdacParams<D>& P) {
  using PA = ParticleArray<D>;
  auto& f = sys.fluid();
  const Box<D>& box = sys.box();
  const auto xf = f.cpositions();
  const auto uf = cols<D>(f, PA::velocity_names);
  const double* m = f.data("m");
  const double* rho = f.data("rho");
  const double* p = f.data("p");
  const double* sig = JOURNAL ? f.data("sigma") : nullptr;
  const auto au = mcols<D>(f, Names<D>::acc);
  double* ap = f.data("ap");

  const bool walls = sys.has_wall();
  const PA& w = walls ? sys.wall() : f;
  const auto xw = w.cpositions();
  const auto uw = cols<D>(w, PA::velocity_names);
  const auto ugw = walls ? cols<D>(w, Names<D>::ghost) : uw;
  const double* mw = w.data("m");
  const double* rhow = w.data("rho");
  const double* pw = w.data("p");
  const double* sigw = (JOURNAL && walls) ? w.data("sigma") : nullptr;
  const double c2 = P.c0 * P.c0;
  const double nu = P.nu, nu_e = P.nu_edac, eta2 = P.eta2, alpha = P.alpha_av, h = P.h, c0 = P.c0;

  // Per-source factors (source_factors.hpp), the scheme's own being V_j^2 (journal: V = 1/sigma),
  // for the fluid and the walls.
  const std::size_t nf = f.size(), nw = walls ? w.size() : 0;
  auto volume2 = [](const double* sg) {
    return [sg](std::size_t j) {
      if constexpr (JOURNAL) {
        const double V = 1.0 / sg[j];
        return V * V;
      } else {
        (void)sg, (void)j;
        return 0.0;
      }
    };
  };
  const SourceFactors sf = source_factors(sys, 0, f, nf, volume2(sig));
  const SourceFactors sw = source_factors(sys, 4, w, nw, volume2(sigw));
  const double *irf = sf.inv_rho, *mrf = sf.m_rho, *prf = sf.p_rho2, *V2f = sf.x;
  const double *irw = sw.inv_rho, *mrw = sw.m_rho, *prw = sw.p_rho2, *V2w = sw.x;

  // The pair terms are the functions of equations/*.hpp, called with the per-particle factors
  // above and two reciprocals a pair, 1/(rho_i + rho_j) and 1/(r^2 + eta2), in place of the
  // formulas' divisions (with a division per quotient the journal form makes nine a pair and the
  // loop waits on the divider); tests/unit/test_rates.py checks the rates against a direct NumPy
  // evaluation of the formulas.
  constexpr int kDp = D, kFields = D + 1;
  const NeighborList& ff = sys.ff();
  const NeighborList& fw = sys.fw();
  for_each_particle_rows(nf, [&](std::size_t i, RowScratch& rs) {
    const auto nbr = fluid_wall_rows<kFields>(rs, ff, fw, walls, i);
    const PaddedRow &rf = nbr.fluid, &rw = nbr.wall;
    double* const* F = nbr.F();
    const Vec<D> xi = load<D>(xf, i);
    const double ui0 = uf[0][i], ui1 = uf[1][i], ui2 = uf[D - 1][i];
    const double rhoi = rho[i], pi = p[i], inv_mi = 1.0 / m[i], inv_rhoi = irf[i];
    const double Vi2 = JOURNAL ? V2f[i] : 0.0;
    const double kvisc = 2.0 * nu * rhoi, kdiff = 2.0 * nu_e * rhoi, kdiv = rhoi * c2;

    // One entry: source mass, density and its factors, pressure, velocity (divergence) and viscous
    // velocity; pr_ = p_i/rho_i^2 or its wall variant (seed).
    auto entry = [&](std::size_t t, double x0, double x1, double x2, double r2, double r, double mj, double rhoj,
                     double V2j, double mrj, double irj, double prj, double pi_, double pri_, double pj, double uj0,
                     double uj1, double uj2, double uv0, double uv1, double uv2) EDACSPH_INLINE {
      const double Fr = kern.F(r);  // grad_i W_ij = Fr x_ij
      const double Fij = Fr * r2;   // x_ij . grad_i W_ij
      const double g0 = Fr * x0, g1 = Fr * x1, g2 = Fr * x2;
      const double ir2 = 1.0 / (r2 + eta2);
      double sp, sv, diff, irs = 0.0;
      if constexpr (JOURNAL || AV) irs = 1.0 / (rhoi + rhoj);
      if constexpr (JOURNAL) {
        const double Xm = eq::ipa_volume_factor(Vi2, V2j, inv_mi);
        const double rr = rhoj * irs;  // rho_j/(rho_i + rho_j)
        sp = eq::ipa_pressure(Xm, pi_, rhoi, pj, rhoj, irs);
        sv = eq::ipa_viscosity(Xm, eq::ipa_coefficient(kvisc, rr), Fij, ir2);
        diff = eq::edac_diffusion_ipa(Xm, eq::ipa_coefficient(kdiff, rr), pi - pj, Fij, ir2);
      } else {
        sp = eq::monaghan_pressure(mj, pri_, prj);
        sv = eq::morris_viscosity(mj, nu, rhoi, rhoj, inv_rhoi, irj, Fij, ir2);
        diff = eq::edac_diffusion_seed(mrj, nu_e, pi - pj, Fij, ir2);
      }
      const double du0 = ui0 - uj0, du1 = ui1 - uj1, du2 = ui2 - uj2;
      if constexpr (AV) {  // Monaghan's, the same c_s on both sides (cbar = c_s), no beta term
        const double uxd = D == 3 ? du0 * x0 + du1 * x1 + du2 * x2 : du0 * x0 + du1 * x1;
        sp += eq::monaghan_av(mj, alpha, 0.0, c0, eq::monaghan_av_mu(h, uxd, ir2), 2.0 * irs, uxd);
      }
      F[0][t] = sp * g0 + sv * (ui0 - uv0);
      F[1][t] = sp * g1 + sv * (ui1 - uv1);
      if constexpr (D == 3) F[2][t] = sp * g2 + sv * (ui2 - uv2);
      const double udg = D == 3 ? du0 * g0 + du1 * g1 + du2 * g2 : du0 * g0 + du1 * g1;
      F[kDp][t] = eq::edac_divergence(kdiv, mrj, udg) + diff;
      (void)x2, (void)g2, (void)uv2, (void)du2, (void)h, (void)alpha, (void)c0, (void)irs, (void)mj, (void)irj,
          (void)prj, (void)pri_, (void)V2j, (void)kvisc, (void)kdiff, (void)inv_rhoi, (void)inv_mi;
    };

    LaneSums<kFields> sums;
    const double pri = pi * inv_rhoi * inv_rhoi;
    row_simd(box, rf, xi, xf,
             [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
               const double uj0 = uf[0][j], uj1 = uf[1][j], uj2 = uf[D - 1][j];
               entry(t, x0, x1, x2, r2, r, m[j], rho[j], V2f[j], mrf[j], irf[j], prf[j], pi, pri, p[j], uj0, uj1, uj2,
                     uj0, uj1, uj2);
             });
    sums.add(F, rf, static_cast<std::int64_t>(i));  // no self term in any rate
    if (walls) {
      const double pi_wall = P.wall_pushes_only ? std::max(pi, 0.0) : pi;
      const double pri_wall = pi_wall * inv_rhoi * inv_rhoi;
      row_simd(box, rw, xi, xw,
               [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
                 entry(t, x0, x1, x2, r2, r, mw[j], rhow[j], V2w[j], mrw[j], irw[j], prw[j], pi_wall, pri_wall, pw[j],
                       uw[0][j], uw[1][j], uw[D - 1][j], ugw[0][j], ugw[1][j], ugw[D - 1][j]);
               });
      sums.add(F, rw);
    }
    for (int a = 0; a < D; ++a) au[a][i] = sums.total(a) + P.g[a];
    ap[i] = sums.total(kDp);
  });
}

template <int D, class K>
void edac_rates(System<D>& sys, const K& kern, const EdacParams<D>& P) {
  const bool av = P.alpha_av > 0.0;
  if (P.journal)
    av ? edac_rates_rows<true, true>(sys, kern, P) : edac_rates_rows<true, false>(sys, kern, P);
  else
    av ? edac_rates_rows<false, true>(sys, kern, P) : edac_rates_rows<false, false>(sys, kern, P);
}

}  // namespace edacsph
