// Weakly compressible SPH (Monaghan 1992, 1994): density evolved by continuity, pressure from the
// Tait equation of state, Monaghan's symmetric momentum equation with artificial viscosity.
//
// One evaluation (wcsph_rates) turns the state (x, u, rho) into rates, in three passes:
//  1. fluid:  p = Tait(rho), c = c(rho)                                  (equations/tait.hpp)
//  2. walls:  Adami pressure p_w (optionally clamped at 0) and ghost velocity (System::wall_bc),
//             then rho_w = Tait^-1(p_w) so that the wall's density matches its pressure (a wall
//             keeping rho0 while p_w != 0 would enter p_w/rho_w^2 inconsistently), and c_w = c(rho_w)
//  3. fluid, one gather over fluid and wall neighbours:
//       arho = sum_j m_j u_ij . grad W  [+ delta-SPH diffusion]           (equations/continuity.hpp)
//       a    = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij [+ R_ij f^4]) grad W
//              [+ Morris viscosity] + g                                   (momentum, artificial_viscosity,
//                                                                          tensile_correction, viscosity)
//       du   = XSPH correction of the advection velocity, fluid sources    (equations/xsph.hpp)
// Wall neighbours enter with their Adami pressure, their Tait-consistent density, their prescribed
// velocity in continuity and artificial viscosity, and their ghost velocity in the laminar viscous
// term (no slip). Every pair term is antisymmetric in i, j among fluid particles, so without walls
// and body force the total momentum is conserved to round-off.
#pragma once

#include "../equations/artificial_viscosity.hpp"
#include "../equations/continuity.hpp"
#include "../equations/momentum.hpp"
#include "../equations/tait.hpp"
#include "../equations/tensile_correction.hpp"
#include "../equations/viscosity.hpp"
#include "../equations/xsph.hpp"
#include "../sph/system.hpp"
#include "source_factors.hpp"

namespace edacsph {

template <int D>
struct WcsphNames {
  static constexpr std::array<const char*, 3> xsph{"u_xsph", "v_xsph", "w_xsph"};
};

template <int D>
struct WcsphParams {
  double rho0 = 1.0, c0 = 10.0, gamma = 7.0;  // Tait EOS
  double h = 0.0, eta2 = 0.0;                 // smoothing length, 0.01 h^2
  double alpha = 0.1, beta = 0.0;             // Monaghan artificial viscosity
  double nu = 0.0;                            // laminar (Morris) kinematic viscosity; 0 = off
  bool tensile = false;                       // Monaghan 2000 artificial pressure
  double dx = 0.0;                            // initial spacing, for f = W/W(dx)
  double delta = 0.0;                         // Molteni-Colagrossi density diffusion; 0 = off
  double xsph = 0.0;                          // XSPH epsilon; 0 = off
  bool clamp_wall_pressure = false;           // p_w >= 0 (free surfaces)
  Vec<D> g = Vec<D>::Zero();
};

// Pass 1 and 2: pressure and sound speed of the fluid, then the walls' Adami state.
template <int D, class K>
void wcsph_state(System<D>& sys, const K& kern, const WcsphParams<D>& P) {
  const eq::Tait tait(P.rho0, P.c0, P.gamma);
  auto& f = sys.fluid();
  const double* rho = f.data("rho");
  double* p = f.data("p");
  double* cs = f.data("cs");
  for_each_particle(f.size(), [&](std::size_t i) {
    p[i] = tait.pressure(rho[i]);
    cs[i] = tait.sound_speed(rho[i]);
  });
  if (!sys.has_wall()) return;
  sys.wall_bc(kern, P.g, P.clamp_wall_pressure);
  auto& w = sys.wall();
  const double* pw = w.data("p");
  double* rhow = w.data("rho");
  double* csw = w.data("cs");
  for_each_particle(w.size(), [&](std::size_t k) {
    rhow[k] = tait.density(pw[k]);
    csw[k] = tait.sound_speed(rhow[k]);
  });
}

// The rates row by row, as tv_rates and edac_rates: every entry's terms in one vectorised loop
// (row_simd), then the sums (LaneSums). The pair terms are the functions of equations/*.hpp, called
// with per-particle factors (p_j/rho_j^2, m_j/rho_j, 1/rho_j, Monaghan's R_j) and two reciprocals a
// pair, 1/(rho_i + rho_j) and 1/(r^2 + eta2), in place of the formulas' divisions
// (tests/unit/test_wcsph.py checks the rates against a direct NumPy evaluation with every option
// on). The options that need the kernel value (tensile correction, XSPH) are chosen at compile
// time; the others enter as factors that are zero when off (a zero term adds +0 to a sum).
template <bool TENSILE, bool XSPH, int D, class K>
void wcsph_rates_rows(System<D>& sys, const K& kern, const WcsphParams<D>& P) {
  using PA = ParticleArray<D>;
  auto& f = sys.fluid();
  const Box<D>& box = sys.box();
  const auto xf = f.cpositions();
  const auto uf = cols<D>(f, PA::velocity_names);
  const double* m = f.data("m");
  const double* rho = f.data("rho");
  const double* p = f.data("p");
  const double* cs = f.data("cs");
  const auto au = mcols<D>(f, Names<D>::acc);
  double* arho = f.data("arho");
  const auto dxs = XSPH ? mcols<D>(f, WcsphNames<D>::xsph) : au;

  const bool walls = sys.has_wall();
  const PA& w = walls ? sys.wall() : f;
  const auto xw = w.cpositions();
  const auto uw = cols<D>(w, PA::velocity_names);
  const auto ugw = walls ? cols<D>(w, Names<D>::ghost) : uw;
  const double* mw = w.data("m");
  const double* rhow = w.data("rho");
  const double* pw = w.data("p");
  const double* csw = w.data("cs");

  const double nu = P.nu, dhc2 = 2.0 * P.delta * P.h * P.c0, eta2 = P.eta2, h = P.h, alpha = P.alpha, beta = P.beta;
  const double inv_wdx = TENSILE ? 1.0 / kern.W(P.dx) : 0.0, eps = P.xsph;

  // Per-source factors (source_factors.hpp), the scheme's own being Monaghan's R_j (tensile), for
  // the fluid and the walls.
  const std::size_t nf = f.size(), nw = walls ? w.size() : 0;
  auto tensile_R = [](const double* pp, const double* rr) {
    return [pp, rr](std::size_t j) { return TENSILE ? eq::tensile_R(pp[j], rr[j]) : 0.0; };
  };
  const SourceFactors sf = source_factors(sys, 0, f, nf, tensile_R(p, rho));
  const SourceFactors sw = source_factors(sys, 4, w, nw, tensile_R(pw, rhow));
  const double *irf = sf.inv_rho, *mrf = sf.m_rho, *prf = sf.p_rho2, *Rf = sf.x;
  const double *irw = sw.inv_rho, *mrw = sw.m_rho, *prw = sw.p_rho2, *Rw = sw.x;

  constexpr int kRho = D, kX = D + 1, kFields = XSPH ? 2 * D + 1 : D + 1;
  const NeighborList& ff = sys.ff();
  const NeighborList& fw = sys.fw();
  for_each_particle_rows(nf, [&](std::size_t i, RowScratch& rs) {
    const auto nbr = fluid_wall_rows<kFields>(rs, ff, fw, walls, i);
    const PaddedRow &rf = nbr.fluid, &rw = nbr.wall;
    double* const* F = nbr.F();
    const Vec<D> xi = load<D>(xf, i);
    const double ui0 = uf[0][i], ui1 = uf[1][i], ui2 = uf[D - 1][i];
    const double rhoi = rho[i], ci = cs[i], pri = prf[i], inv_rhoi = irf[i], Ri = Rf[i];

    // One entry: source mass, density and its factors, sound speed, velocity (continuity, XSPH)
    // and viscous velocity. Returns 2/(rho_i + rho_j) for the XSPH term.
    auto entry = [&](std::size_t t, double x0, double x1, double x2, double r2, double r, double mj, double rhoj,
                     double prj, double mrj, double irj, double Rj, double cj, double uj0, double uj1, double uj2,
                     double uv0, double uv1, double uv2) EDACSPH_INLINE {
      const double Fr = kern.F(r);  // grad_i W_ij = Fr x_ij
      const double Fij = Fr * r2;   // x_ij . grad_i W_ij
      const double g0 = Fr * x0, g1 = Fr * x1, g2 = Fr * x2;
      const double ir2 = 1.0 / (r2 + eta2);
      const double irs2 = 2.0 / (rhoi + rhoj);  // 1/rho_bar
      const double du0 = ui0 - uj0, du1 = ui1 - uj1, du2 = ui2 - uj2;
      const double udg = D == 3 ? du0 * g0 + du1 * g1 + du2 * g2 : du0 * g0 + du1 * g1;
      // continuity + density diffusion (0 when delta = 0)
      F[kRho][t] = eq::continuity(mj, udg) + eq::density_diffusion(dhc2, rhoi - rhoj, Fij, ir2, mrj);
      double s = eq::monaghan_pressure(mj, pri, prj);
      const double uxd = D == 3 ? du0 * x0 + du1 * x1 + du2 * x2 : du0 * x0 + du1 * x1;
      s += eq::monaghan_av(mj, alpha, beta, 0.5 * (ci + cj), eq::monaghan_av_mu(h, uxd, ir2), irs2, uxd);
      if constexpr (TENSILE) s += eq::tensile_correction(mj, Ri, Rj, kern.W(r) * inv_wdx);
      const double sv = eq::morris_viscosity(mj, nu, rhoi, rhoj, inv_rhoi, irj, Fij, ir2);  // 0 when nu = 0
      F[0][t] = s * g0 + sv * (ui0 - uv0);
      F[1][t] = s * g1 + sv * (ui1 - uv1);
      if constexpr (D == 3) F[2][t] = s * g2 + sv * (ui2 - uv2);
      (void)x2, (void)g2, (void)uv2, (void)du2, (void)Rj, (void)Ri, (void)inv_wdx;
      return irs2;
    };

    LaneSums<kFields> sums;
    row_simd(box, rf, xi, xf,
             [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
               const double uj0 = uf[0][j], uj1 = uf[1][j], uj2 = uf[D - 1][j];
               const double irs2 = entry(t, x0, x1, x2, r2, r, m[j], rho[j], prf[j], mrf[j], irf[j], Rf[j], cs[j], uj0,
                                         uj1, uj2, uj0, uj1, uj2);
               if constexpr (XSPH) {
                 const double c = eq::xsph_factor(eps, m[j], kern.W(r), irs2);
                 F[kX][t] = c * (ui0 - uj0);
                 F[kX + 1][t] = c * (ui1 - uj1);
                 if constexpr (D == 3) F[kX + 2][t] = c * (ui2 - uj2);
               }
               (void)irs2;
             });
    sums.add(F, rf, static_cast<std::int64_t>(i));  // no self term in any rate
    if (walls) {
      row_simd(box, rw, xi, xw,
               [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
                 entry(t, x0, x1, x2, r2, r, mw[j], rhow[j], prw[j], mrw[j], irw[j], Rw[j], csw[j], uw[0][j], uw[1][j],
                       uw[D - 1][j], ugw[0][j], ugw[1][j], ugw[D - 1][j]);
                 if constexpr (XSPH)  // XSPH smooths over fluid neighbours only
                   for (int a = 0; a < D; ++a) F[kX + a][t] = 0.0;
               });
      sums.add(F, rw);
    }
    for (int a = 0; a < D; ++a) au[a][i] = sums.total(a) + P.g[a];
    arho[i] = sums.total(kRho);
    if constexpr (XSPH)
      for (int a = 0; a < D; ++a) dxs[a][i] = sums.total(kX + a);
  });
}

template <int D, class K>
void wcsph_rates(System<D>& sys, const K& kern, const WcsphParams<D>& P) {
  if (P.tensile && !(P.dx > 0.0)) throw InputError("wcsph: the tensile correction needs dx > 0");
  wcsph_state(sys, kern, P);
  const bool xsph = P.xsph != 0.0;
  if (P.tensile)
    xsph ? wcsph_rates_rows<true, true>(sys, kern, P) : wcsph_rates_rows<true, false>(sys, kern, P);
  else
    xsph ? wcsph_rates_rows<false, true>(sys, kern, P) : wcsph_rates_rows<false, false>(sys, kern, P);
}

// Move the fluid by s times its XSPH correction (x += s du), then wrap periodic axes. Used after
// pec_predict (s = dt/2) and pec_correct (s = dt) so that x advances with u + du.
template <int D>
void xsph_advect(System<D>& sys, double s) {
  auto& f = sys.fluid();
  const auto x = f.positions();
  const auto du = cols<D>(f, WcsphNames<D>::xsph);
  for_each_particle(f.size(), [&](std::size_t i) {
    for (int a = 0; a < D; ++a) x[a][i] += s * du[a][i];
  });
  sys.wrap_fluid();
}

}  // namespace edacsph
