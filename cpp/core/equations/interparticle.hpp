// Factors of the inter-particle averaged (number-density) pair terms of Hu & Adams (2006) and
// Adami, Hu & Adams (2013), which the EDAC journal form and the TVF share: volumes V = 1/sigma.
#pragma once

namespace edacsph::eq {

// X_ij = (V_i^2 + V_j^2)/m_i, from V_i^2, V_j^2 and 1/m_i.
inline double ipa_volume_factor(double Vi2, double Vj2, double inv_mi) { return (Vi2 + Vj2) * inv_mi; }

// The inter-particle average of a coefficient k rho (viscosity: k = nu; EDAC's pressure diffusion:
// k = nu_edac), 2 k rho_i rho_j/(rho_i + rho_j), from 2 k rho_i and rho_j/(rho_i + rho_j): a
// harmonic mean of k rho with one k, finite for k = 0.
inline double ipa_coefficient(double two_k_rhoi, double rhoj_over_sum) { return two_k_rhoi * rhoj_over_sum; }

}  // namespace edacsph::eq
