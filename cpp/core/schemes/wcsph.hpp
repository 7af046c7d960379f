// Weakly compressible SPH (Monaghan 1992, 1994): density evolved by continuity, pressure from the
// Tait equation of state, Monaghan's symmetric momentum equation with artificial viscosity.
//
// One evaluation (wcsph_rates) turns the state (x, u, rho) into rates, in three passes:
//  1. fluid:  p = Tait(rho), c = c(rho)                                  (equations/tait.hpp)
//  2. walls:  Adami pressure p_w (optionally clamped at 0) and ghost velocity (System::wall_bc),
//             then rho_w = Tait^-1(p_w) so that the wall's density matches its pressure (a wall
//             keeping rho0 while p_w != 0 would enter p_w/rho_w^2 inconsistently), and c_w = c(rho_w)
//  3. the pair terms, run by the rate driver (sph/rate_driver.hpp) over fluid and wall neighbours:
//       arho = Continuity [+ DensityDiffusion]
//       a    = MonaghanPressure + ArtificialViscosity [+ TensileCorrection] + MorrisViscosity + g
//       du   = [Xsph], fluid sources
// Wall neighbours enter with their Adami pressure, their Tait-consistent density, their prescribed
// velocity in continuity and artificial viscosity, and their ghost velocity in the laminar viscous
// term (no slip). Every pair term is antisymmetric in i, j among fluid particles, so without walls
// and body force the total momentum is conserved to round-off.
// Compile-time options (terms present or absent): the tensile correction and XSPH, which need the
// kernel value; the artificial viscosity, Morris viscosity and density diffusion are always in the
// list and vanish with their coefficient (a zero term adds +0 to a sum).
#pragma once

#include "../equations/artificial_viscosity.hpp"
#include "../equations/continuity.hpp"
#include "../equations/momentum.hpp"
#include "../equations/tait.hpp"
#include "../equations/tensile_correction.hpp"
#include "../equations/viscosity.hpp"
#include "../equations/xsph.hpp"
#include "../sph/rate_driver.hpp"
#include "params.hpp"

namespace edacsph {

struct WcsphParams {
  double rho0 = 1.0, c0 = 10.0, gamma = 7.0;  // Tait EOS
  std::optional<double> eta2;                 // regulariser of 1/(r^2 + eta2); unset: 0.01 h^2
  double alpha = 0.1, beta = 0.0;             // Monaghan artificial viscosity
  double nu = 0.0;                            // laminar (Morris) kinematic viscosity; 0 = off
  bool tensile = false;                       // Monaghan 2000 artificial pressure
  double dx = 0.0;                            // initial spacing, for f = W/W(dx)
  double delta = 0.0;                         // Molteni-Colagrossi density diffusion; 0 = off
  double xsph = 0.0;                          // XSPH epsilon; 0 = off
  bool clamp_wall_pressure = false;           // p_w >= 0 (free surfaces)
  std::vector<double> g;

  void validate() const {
    check_finite("WcsphParams", "rho0", rho0, true);
    check_finite("WcsphParams", "c0", c0, true);
    require_param(std::isfinite(gamma) && gamma >= 1.0, "WcsphParams",
                  "gamma must be a finite number >= 1, got " + std::to_string(gamma));
    check_finite("WcsphParams", "alpha", alpha);
    check_finite("WcsphParams", "beta", beta);
    check_finite("WcsphParams", "nu", nu);
    check_finite("WcsphParams", "dx", dx);
    check_finite("WcsphParams", "delta", delta);
    check_finite("WcsphParams", "xsph", xsph);
    require_param(!tensile || dx > 0.0, "WcsphParams", "the tensile correction needs dx > 0");
    check_common("WcsphParams", eta2, g);
  }
};

// Pass 1 and 2: pressure and sound speed of the fluid, then the walls' Adami state.
template <int D, class K>
void wcsph_state(System<D>& sys, const K& kern, const WcsphParams& P, const Vec<D>& g) {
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
  sys.wall_bc(kern, g, P.clamp_wall_pressure);
  auto& w = sys.wall();
  const double* pw = w.data("p");
  double* rhow = w.data("rho");
  double* csw = w.data("cs");
  for_each_particle(w.size(), [&](std::size_t k) {
    rhow[k] = tait.density(pw[k]);
    csw[k] = tait.sound_speed(rhow[k]);
  });
}

template <int D, class K>
void wcsph_rates(System<D>& sys, const K& kern, const WcsphParams& P) {
  P.validate();
  const double h = sys.h();
  const RateSetup<D> setup{eta2_or_default(P.eta2, h), body_force<D>("WcsphParams", P.g)};
  wcsph_state(sys, kern, P, setup.g);
  const double inv_wdx = P.tensile ? 1.0 / kern.W(P.dx) : 0.0;
  const auto head = std::make_tuple(Continuity{}, DensityDiffusion{2.0 * P.delta * h * P.c0}, MonaghanPressure{},
                                    ArtificialViscosity<true>{P.alpha, P.beta, h, 0.0});
  with_flags(
      [&](auto tensile, auto xsph) {
        run_terms(sys, kern, setup,
                  std::tuple_cat(head, term_if<decltype(tensile)::value>(TensileCorrection{inv_wdx}),
                                 std::make_tuple(MorrisViscosity{P.nu}), term_if<decltype(xsph)::value>(Xsph{P.xsph})));
      },
      P.tensile, P.xsph != 0.0);
}

// Move the fluid by s times its XSPH correction (x += s du), then wrap periodic axes. Used after
// pec_predict (s = dt/2) and pec_correct (s = dt) so that x advances with u + du.
template <int D>
void xsph_advect(System<D>& sys, double s) {
  auto& f = sys.fluid();
  const auto x = f.positions();
  const auto du = cols<D>(f, Names<D>::xsph);
  for_each_particle(f.size(), [&](std::size_t i) {
    for (int a = 0; a < D; ++a) x[a][i] += s * du[a][i];
  });
  sys.wrap_fluid();
}

}  // namespace edacsph
