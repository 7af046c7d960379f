// State stages of the Transport Velocity Formulation (Adami, Hu & Adams 2013). The rates are
// tv_rates (schemes/transport_velocity.hpp) without the average-pressure shift and without the
// EDAC pressure rate; these stages close the system with the linear equation of state:
//   fluid:  p_i = p0 (rho_i/rho0 - 1)        after summation density rho_i = m_i sigma_i
//   walls:  rho_w = rho0 (p_w/p0 + 1)        after the Adami wall pressure p_w (System::wall_bc)
// The wall density enters the inter-particle averaged pressure and viscosity of fluid-wall pairs.
#pragma once

#include "../equations/eos.hpp"
#include "../sph/system.hpp"

namespace edacsph {

template <int D>
void linear_eos(System<D>& sys, double rho0, double p0) {
  auto& f = sys.fluid();
  const double* rho = f.data("rho");
  double* p = f.data("p");
  for_each_particle(f.size(), [&](std::size_t i) { p[i] = eq::linear_eos_pressure(rho[i], rho0, p0); });
}

template <int D>
void wall_density_from_pressure(System<D>& sys, double rho0, double p0) {
  if (!sys.has_wall()) return;
  auto& w = sys.wall();
  const double* p = w.data("p");
  double* rho = w.data("rho");
  for_each_particle(w.size(), [&](std::size_t k) { rho[k] = eq::linear_eos_density(p[k], rho0, p0); });
}

}  // namespace edacsph
