// Time integration of the fluid, as particle-wise updates (no neighbours).
//
// PEC midpoint (predict-evaluate-correct, one rate evaluation per step, as PySPH's EDACStep):
//   save:     q0 = q
//   predict:  u = u0 + dt/2 a,  p = p0 + dt/2 p',  x = x0 + dt/2 u0      (a, p' from the last evaluation)
//   evaluate: a, p' at the midpoint state
//   correct:  x = x0 + dt u_mid,  u = u0 + dt a,  p = p0 + dt p'
// Second order in dt for a fixed step. `scalars` names the extra evolved scalars (p for EDAC,
// rho for WCSPH) with their rate property names.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "system.hpp"

namespace edacsph {

struct ScalarVar {
  std::string value, rate, saved;
};

template <int D>
void pec_predict(ParticleArray<D>& f, double dt, const std::vector<ScalarVar>& scalars) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto x0 = mcols<D>(f, Names<D>::x0);
  const auto u0 = mcols<D>(f, Names<D>::u0);
  const double hdt = 0.5 * dt;
  for_each_particle(f.size(), [&](std::size_t i) {
    for (int d = 0; d < D; ++d) {
      x0[d][i] = x[d][i];
      u0[d][i] = u[d][i];
      x[d][i] = x0[d][i] + hdt * u0[d][i];
      u[d][i] = u0[d][i] + hdt * a[d][i];
    }
  });
  for (const auto& s : scalars) {
    double* v = f.data(s.value);
    double* v0 = f.data(s.saved);
    const double* r = f.data(s.rate);
    for_each_particle(f.size(), [&](std::size_t i) {
      v0[i] = v[i];
      v[i] = v0[i] + hdt * r[i];
    });
  }
}

template <int D>
void pec_correct(ParticleArray<D>& f, double dt, const std::vector<ScalarVar>& scalars) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto x0 = cols<D>(f, Names<D>::x0);
  const auto u0 = cols<D>(f, Names<D>::u0);
  for_each_particle(f.size(), [&](std::size_t i) {
    for (int d = 0; d < D; ++d) {
      x[d][i] = x0[d][i] + dt * u[d][i];  // u is the midpoint velocity here
      u[d][i] = u0[d][i] + dt * a[d][i];
    }
  });
  for (const auto& s : scalars) {
    double* v = f.data(s.value);
    const double* v0 = f.data(s.saved);
    const double* r = f.data(s.rate);
    for_each_particle(f.size(), [&](std::size_t i) { v[i] = v0[i] + dt * r[i]; });
  }
}

// A carried rate as stored: the nearest float32 with `bits` significant bits (2..24; ties away
// from zero), returned as a double. Only the next step's predictor (or first kick) reads a carried
// rate, in an O(dt) term that is itself half a step old, so 16 bits (2^-16 relative) sit far below
// its own error; a snapshot then holds it exactly with its low byte zero. Non-finite values pass
// through unchanged (a blow-up must stay visible).
inline double round_to_float_bits(double v, int bits) {
  const float f = static_cast<float>(v);
  if (!std::isfinite(f) || bits >= 24) return static_cast<double>(f);
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  const int drop = 24 - bits;
  // adding half the dropped unit carries into the exponent when the mantissa overflows: still
  // the nearest value; a result past FLT_MAX becomes inf, as float32 rounding would
  b = (b + (std::uint32_t{1} << (drop - 1))) & ~((std::uint32_t{1} << drop) - 1);
  float r;
  std::memcpy(&r, &b, sizeof r);
  return static_cast<double>(r);
}

// First non-finite value among the named properties: (property, index), or ("", -1) if all finite.
template <int D>
std::pair<std::string, std::int64_t> first_non_finite(const ParticleArray<D>& pa, const std::vector<std::string>& props) {
  for (const auto& name : props) {
    const double* v = pa.data(name);
    for (std::size_t i = 0; i < pa.size(); ++i)
      if (!std::isfinite(v[i])) return {name, static_cast<std::int64_t>(i)};
  }
  return {"", -1};
}

}  // namespace edacsph

namespace edacsph {

// PEC midpoint with a transport velocity u^ (the EDAC-TV stepper of the reference implementation):
//   predict:  u = u0 + dt/2 a,  u^ = u + dt/2 a^,  x = x0 + dt/2 u^,  scalars as pec_predict
//   correct:  u = u0 + dt a,    u^ = u + dt a^,    x = x0 + dt u^
template <int D>
void pec_tv_step(ParticleArray<D>& f, double dt, const std::vector<ScalarVar>& scalars, bool predict) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto ah = cols<D>(f, std::array<const char*, 3>{"auhat", "avhat", "awhat"});
  const auto uh = mcols<D>(f, std::array<const char*, 3>{"uhat", "vhat", "what"});
  const auto x0 = mcols<D>(f, Names<D>::x0);
  const auto u0 = mcols<D>(f, Names<D>::u0);
  const double s = predict ? 0.5 * dt : dt;
  for_each_particle(f.size(), [&](std::size_t i) {
    for (int d = 0; d < D; ++d) {
      if (predict) {
        x0[d][i] = x[d][i];
        u0[d][i] = u[d][i];
      }
      u[d][i] = u0[d][i] + s * a[d][i];
      uh[d][i] = u[d][i] + s * ah[d][i];
      x[d][i] = x0[d][i] + s * uh[d][i];
    }
  });
  for (const auto& sv : scalars) {
    double* v = f.data(sv.value);
    double* v0 = f.data(sv.saved);
    const double* r = f.data(sv.rate);
    for_each_particle(f.size(), [&](std::size_t i) {
      if (predict) v0[i] = v[i];
      v[i] = v0[i] + s * r[i];
    });
  }
}

// Kick-drift-kick with transport velocity (Adami, Hu & Adams 2013, eqs. 14-17), two halves around
// one evaluation at the new positions:
//   first:  u = u + dt/2 a,  u^ = u + dt/2 a^,  x = x + dt u^      (then evaluate a, a^)
//   second: u = u + dt/2 a
template <int D>
void kdk_tv_step(ParticleArray<D>& f, double dt, bool first) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto ah = cols<D>(f, std::array<const char*, 3>{"auhat", "avhat", "awhat"});
  const auto uh = mcols<D>(f, std::array<const char*, 3>{"uhat", "vhat", "what"});
  const double hdt = 0.5 * dt;
  for_each_particle(f.size(), [&](std::size_t i) {
    for (int d = 0; d < D; ++d) {
      u[d][i] += hdt * a[d][i];
      if (first) {
        uh[d][i] = u[d][i] + hdt * ah[d][i];
        x[d][i] += dt * uh[d][i];
      }
    }
  });
}

}  // namespace edacsph
