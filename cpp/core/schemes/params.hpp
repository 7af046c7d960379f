// What every scheme's parameters share: the body force (given with the system's dimension) and
// eta2, the regulariser of 1/(r^2 + eta2) (unset: 0.01 h^2), checked where a stage starts.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../types.hpp"

namespace edacsph {

inline void require_param(bool ok, const char* scheme, const std::string& what) {
  if (!ok) throw InputError(std::string(scheme) + ": " + what);
}

inline void check_finite(const char* scheme, const char* name, double v, bool positive = false) {
  const bool ok = std::isfinite(v) && (positive ? v > 0.0 : v >= 0.0);
  require_param(
      ok, scheme,
      std::string(name) + " must be a finite number " + (positive ? "> 0" : ">= 0") + ", got " + std::to_string(v));
}

inline void check_common(const char* scheme, const std::optional<double>& eta2, const std::vector<double>& g) {
  if (eta2) check_finite(scheme, "eta2", *eta2, true);
  for (double v : g) require_param(std::isfinite(v), scheme, "g must have finite components");
  require_param(g.empty() || g.size() == 2 || g.size() == 3, scheme,
                "g must have 2 or 3 components, got " + std::to_string(g.size()));
}

template <int D>
Vec<D> body_force(const char* scheme, const std::vector<double>& g) {
  Vec<D> out = Vec<D>::Zero();
  if (g.empty()) return out;
  require_param(g.size() == static_cast<std::size_t>(D), scheme,
                "g has " + std::to_string(g.size()) + " components, the system is " + std::to_string(D) + "D");
  for (int a = 0; a < D; ++a) out[a] = g[static_cast<std::size_t>(a)];
  return out;
}

inline double eta2_or_default(const std::optional<double>& eta2, double h) { return eta2 ? *eta2 : 0.01 * h * h; }

}  // namespace edacsph
