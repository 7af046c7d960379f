// Number density by kernel summation: sigma_i = sum_j W_ij over every neighbour, self included.
// Particle volume V_i = 1/sigma_i and density rho_i = m_i sigma_i (Hu & Adams 2006, eq. 8;
// Adami, Hu & Adams 2013, eq. 10). In EDAC's journal form it is only a weight in the pair terms.
#pragma once

namespace edacsph::eq {

template <class K>
inline double number_density_term(const K& kern, double r) {
  return kern.W(r);
}

}  // namespace edacsph::eq
