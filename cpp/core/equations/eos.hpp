// Linear (gamma = 1) equation of state of the Transport Velocity Formulation (Adami, Hu & Adams
// 2013, J. Comput. Phys. 241, eq. 7 with gamma = 1 and no offset; the reference implementation's
// TVF scheme uses the same law):
//   p = p0 (rho/rho0 - 1),   p0 = rho0 c0^2
// and its inverse, used to give wall particles the density that matches their extrapolated Adami
// pressure (Adami, Hu & Adams 2012, after eq. 28):
//   rho_w = rho0 (p_w/p0 + 1)
#pragma once

namespace edacsph::eq {

inline double linear_eos_pressure(double rho, double rho0, double p0) { return p0 * (rho / rho0 - 1.0); }

inline double linear_eos_density(double p, double rho0, double p0) { return rho0 * (p / p0 + 1.0); }

}  // namespace edacsph::eq
