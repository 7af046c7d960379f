// Linear equation of state of the Transport Velocity Formulation (Adami, Hu & Adams 2013,
// J. Comput. Phys. 241: the Tait form p = p0 [(rho/rho0)^gamma - 1] + X with gamma = 1, X = 0, as
// the reference implementation's TVF scheme uses it):
//   p = p0 (rho/rho0 - 1),   p0 = rho0 c0^2
// and its inverse, which gives a wall particle the density that belongs to its extrapolated
// pressure (Adami, Hu & Adams 2012, J. Comput. Phys. 231: wall density from the wall pressure
// through the fluid's equation of state):
//   rho_w = rho0 (p_w/p0 + 1)
#pragma once

namespace edacsph::eq {

inline double linear_eos_pressure(double rho, double rho0, double p0) { return p0 * (rho / rho0 - 1.0); }

inline double linear_eos_density(double p, double rho0, double p0) { return rho0 * (p / p0 + 1.0); }

}  // namespace edacsph::eq
