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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../parallel.hpp"
#include "system.hpp"

namespace edacsph {

struct ScalarVar {
  std::string value, rate, saved;
};

// An evolved scalar's columns (value, rate, saved), looked up before any parallel region (a
// missing property throws there, not inside the region).
struct ScalarCols {
  double* v;
  const double* r;
  double* v0;
};
// The loops of a step share one parallel region without barriers between them, so no column may
// be written by two of them or written by one and read by another: checked here.
template <int D>
std::vector<ScalarCols> scalar_cols(ParticleArray<D>& f, const std::vector<ScalarVar>& scalars) {
  std::vector<ScalarCols> c;
  std::vector<const double*> written;
  for (int a = 0; a < D; ++a) {
    written.push_back(f.positions()[a]);
    written.push_back(f.velocities()[a]);
  }
  for (const auto& sv : scalars) {
    c.push_back({f.data(sv.value), f.data(sv.rate), f.data(sv.saved)});
    written.push_back(c.back().v);
    written.push_back(c.back().v0);
  }
  auto count = [&](const double* p) { return std::count(written.begin(), written.end(), p); };
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (count(c[k].v) != 1 || count(c[k].v0) != 1 || count(c[k].r) != 0)
      throw InputError("integrator: the evolved scalar '" + scalars[k].value +
                       "' shares a column with another evolved quantity (value, rate and saved copy "
                       "must be distinct properties)");
  }
  return c;
}

// The evolved scalars' half of a PEC step, inside a parallel region (no barrier at the end).
inline void pec_scalars(std::size_t n, double s, const std::vector<ScalarCols>& scalars, bool predict) {
  for (const auto& c : scalars) {
    double* v = c.v;
    double* v0 = c.v0;
    const double* r = c.r;
    if (predict) {
      simd_loop_nowait(n, [=](std::size_t i) {
        v0[i] = v[i];
        v[i] = v[i] + s * r[i];
      });
    } else {
      simd_loop_nowait(n, [=](std::size_t i) { v[i] = v0[i] + s * r[i]; });
    }
  }
}

template <int D>
void pec_predict(ParticleArray<D>& f, double dt, const std::vector<ScalarVar>& scalars) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto x0 = mcols<D>(f, Names<D>::x0);
  const auto u0 = mcols<D>(f, Names<D>::u0);
  const double hdt = 0.5 * dt;
  const auto sc = scalar_cols(f, scalars);
#pragma omp parallel
  {
    for (int d = 0; d < D; ++d) {
      double *xd = x[d], *ud = u[d], *x0d = x0[d], *u0d = u0[d];
      const double* ad = a[d];
      simd_loop_nowait(f.size(), [=](std::size_t i) {
        const double xi = xd[i], ui = ud[i];
        x0d[i] = xi;
        u0d[i] = ui;
        xd[i] = xi + hdt * ui;
        ud[i] = ui + hdt * ad[i];
      });
    }
    pec_scalars(f.size(), hdt, sc, true);
  }
}

// `after()`, if given to a step, runs on every thread of the step's region once its elementwise loops
// are handed out (System::wrap_fluid_in_region after a correction: one region fewer a step).
struct NoAfter {
  void operator()() const {}
};

template <int D, class After = NoAfter>
void pec_correct(ParticleArray<D>& f, double dt, const std::vector<ScalarVar>& scalars, After&& after = {}) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto x0 = cols<D>(f, Names<D>::x0);
  const auto u0 = cols<D>(f, Names<D>::u0);
  const auto sc = scalar_cols(f, scalars);
#pragma omp parallel
  {
    for (int d = 0; d < D; ++d) {
      double *xd = x[d], *ud = u[d];
      const double *x0d = x0[d], *u0d = u0[d], *ad = a[d];
      simd_loop_nowait(f.size(), [=](std::size_t i) {
        xd[i] = x0d[i] + dt * ud[i];  // u is the midpoint velocity here
        ud[i] = u0d[i] + dt * ad[i];
      });
    }
    pec_scalars(f.size(), dt, sc, false);
    after();
  }
}

// A carried rate as stored: the nearest value with `bits` significant bits (2..24; ties away from
// zero), as a float32 (it then holds it exactly) returned as a double; 24 is the plain float32
// conversion (ties to even), as before this option existed, so that older runs restart exactly.
// Only the next step's predictor (or first kick) reads a carried rate, in an O(dt) term that is
// itself half a step old, so 16 bits (2^-16 relative) sit far below its own error; a snapshot then
// holds it with its low byte zero. Branch-free (it vectorises); non-finite values pass through
// unchanged (a blow-up must stay visible). Rounded from the double directly: rounding to float32
// first and then to fewer bits could miss the nearest value by one unit.
inline double round_to_float_bits(double v, int bits) {
  if (bits >= 24) return static_cast<double>(static_cast<float>(v));
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  const int drop = 53 - bits;  // 30 .. 51
  const std::uint64_t half = std::uint64_t{1} << (drop - 1);
  const std::uint64_t mask = ~((std::uint64_t{1} << drop) - 1u);
  // adding half the dropped unit carries into the exponent when the mantissa overflows: still
  // the nearest value
  const bool finite = (b & 0x7FF0000000000000ull) != 0x7FF0000000000000ull;
  const std::uint64_t r = finite ? (b + half) & mask : b;
  double out;
  std::memcpy(&out, &r, sizeof out);
  // exact in float32 (<= 24 significant bits) within its normal range; beyond FLT_MAX it becomes
  // inf, below FLT_MIN it loses bits as any float32 would
  return static_cast<double>(static_cast<float>(out));
}

// First non-finite value among the named properties: (property, index), or ("", -1) if all finite.
template <int D>
std::pair<std::string, std::int64_t> first_non_finite(const ParticleArray<D>& pa,
                                                      const std::vector<std::string>& props) {
  const auto n = static_cast<std::int64_t>(pa.size());
  std::vector<const double*> cols;
  for (const auto& name : props) cols.push_back(pa.data(name));
  // A vectorised screen of every property in one parallel region first (v * 0 is NaN exactly for
  // NaN and +-inf), each thread over its own contiguous chunk; the index search only for a
  // property that failed it.
  std::vector<int> bad(cols.size(), 0);
#pragma omp parallel
  {
    const auto [b, e] = thread_share(n, thread_num(), num_threads());
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const double* v = cols[k];
      double screen = 0.0;
#pragma omp simd reduction(+ : screen)
      for (std::int64_t i = b; i < e; ++i) screen += v[i] * 0.0;
      if (std::isnan(screen)) {
#pragma omp atomic write
        bad[k] = 1;
      }
    }
  }
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (!bad[k]) continue;
    for (std::int64_t i = 0; i < n; ++i)
      if (!std::isfinite(cols[k][i])) return {props[k], i};
  }
  return {"", -1};
}

// First value beyond its bound among the named properties: (property, index, value), or
// ("", -1, 0) when every |v| <= bound. NaN is beyond any bound and a bound of DBL_MAX screens for
// non-finite values only. The bounds are the blow-up guard's (docs/schemes.md, "When a run is
// stopped"): a count of the values beyond, vectorised, each thread over its own contiguous chunk;
// the index search only for a property that failed. Small arrays run on one thread: waking the
// others would cost more than the scan.
template <int D>
std::tuple<std::string, std::int64_t, double> first_beyond(const ParticleArray<D>& pa,
                                                           const std::vector<std::string>& props,
                                                           const std::vector<double>& bounds) {
  if (bounds.size() != props.size()) throw InputError("first_beyond: one bound per property");
  const auto n = static_cast<std::int64_t>(pa.size());
  std::vector<const double*> cols;
  for (const auto& name : props) cols.push_back(pa.data(name));
  std::vector<int> bad(cols.size(), 0);
  const bool parallel = n * static_cast<std::int64_t>(cols.size()) > (std::int64_t{1} << 18);
#pragma omp parallel if (parallel)
  {
    const auto [b, e] = thread_share(n, thread_num(), num_threads());
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const double* v = cols[k];
      const double lim = bounds[k];
      std::int64_t beyond = 0;
#pragma omp simd reduction(+ : beyond)
      for (std::int64_t i = b; i < e; ++i) beyond += !(std::fabs(v[i]) <= lim);
      if (beyond) {
#pragma omp atomic write
        bad[k] = 1;
      }
    }
  }
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (!bad[k]) continue;
    for (std::int64_t i = 0; i < n; ++i)
      if (!(std::fabs(cols[k][i]) <= bounds[k])) return {props[k], i, cols[k][i]};
  }
  return {"", -1, 0.0};
}

// Kinetic energy sum_i m_i |u_i|^2 / 2. Fixed blocks of particles, each summed in one order and
// joined in block order: the same bits for any thread count (the guard's decision must not
// depend on it).
template <int D>
double kinetic_energy(const ParticleArray<D>& pa) {
  constexpr std::int64_t kBlock = 4096;
  const auto n = static_cast<std::int64_t>(pa.size());
  const std::int64_t nb = (n + kBlock - 1) / kBlock;
  const double* m = pa.data("m");
  const double* u = pa.data("u");
  const double* v = pa.data("v");
  const double* w = D == 3 ? pa.data("w") : u;  // read only in 3D
  std::vector<double> part(static_cast<std::size_t>(nb), 0.0);
#pragma omp parallel for schedule(static) if (n > (std::int64_t{1} << 16))
  for (std::int64_t q = 0; q < nb; ++q) {
    const std::int64_t b = q * kBlock, e = std::min(n, b + kBlock);
    double s = 0.0;
#pragma omp simd reduction(+ : s)
    for (std::int64_t i = b; i < e; ++i) {
      double u2 = u[i] * u[i] + v[i] * v[i];
      if constexpr (D == 3) u2 += w[i] * w[i];
      s += m[i] * u2;
    }
    part[static_cast<std::size_t>(q)] = s;
  }
  double e = 0.0;
  for (double s : part) e += s;
  return 0.5 * e;
}

// One transport-velocity kick and drift along one axis, inside a parallel region (no barrier):
//   u = ub + sk a,  u^ = u + sk a^,  x = xb + sd u^
// ub, xb are u, x themselves (KDK) or the step's saved start (PEC); with SAVE, u and x are first
// copied there (the PEC predictor). One loop for both steppers.
template <bool SAVE>
inline void tv_kick_drift(std::size_t n, double* u, double* uh, double* x, double* ub, double* xb, const double* a,
                          const double* ah, double sk, double sd) {
  simd_loop_nowait(n, [=](std::size_t i) {
    double us, xs;
    if constexpr (SAVE) {
      us = u[i];
      xs = x[i];
      ub[i] = us;
      xb[i] = xs;
    } else {
      us = ub[i];
      xs = xb[i];
    }
    const double un = us + sk * a[i];
    const double uhn = un + sk * ah[i];
    u[i] = un;
    uh[i] = uhn;
    x[i] = xs + sd * uhn;
  });
}

// PEC midpoint with a transport velocity u^ (the EDAC-TV stepper of the reference implementation):
//   predict:  u = u0 + dt/2 a,  u^ = u + dt/2 a^,  x = x0 + dt/2 u^,  scalars as pec_predict
//   correct:  u = u0 + dt a,    u^ = u + dt a^,    x = x0 + dt u^
template <int D, class After = NoAfter>
void pec_tv_step(ParticleArray<D>& f, double dt, const std::vector<ScalarVar>& scalars, bool predict,
                 After&& after = {}) {
  const auto x = f.positions();
  const auto u = f.velocities();
  const auto a = cols<D>(f, Names<D>::acc);
  const auto ah = cols<D>(f, std::array<const char*, 3>{"auhat", "avhat", "awhat"});
  const auto uh = mcols<D>(f, std::array<const char*, 3>{"uhat", "vhat", "what"});
  const auto x0 = mcols<D>(f, Names<D>::x0);
  const auto u0 = mcols<D>(f, Names<D>::u0);
  const double s = predict ? 0.5 * dt : dt;
  const auto sc = scalar_cols(f, scalars);
#pragma omp parallel
  {
    for (int d = 0; d < D; ++d) {
      if (predict)
        tv_kick_drift<true>(f.size(), u[d], uh[d], x[d], u0[d], x0[d], a[d], ah[d], s, s);
      else
        tv_kick_drift<false>(f.size(), u[d], uh[d], x[d], u0[d], x0[d], a[d], ah[d], s, s);
    }
    pec_scalars(f.size(), s, sc, predict);
    after();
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
#pragma omp parallel
  for (int d = 0; d < D; ++d) {
    if (first) {
      tv_kick_drift<false>(f.size(), u[d], uh[d], x[d], u[d], x[d], a[d], ah[d], hdt, dt);
    } else {
      double* ud = u[d];
      const double* ad = a[d];
      simd_loop_nowait(f.size(), [=](std::size_t i) { ud[i] = ud[i] + hdt * ad[i]; });
    }
  }
}

}  // namespace edacsph
