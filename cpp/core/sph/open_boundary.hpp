// Inlets and outlets: buffer zones of particles that live in the fluid array, told apart by the
// property `ob_zone` (0: fluid, k + 1: in zone k). docs/open_boundaries.md gives the equations.
//
// A zone is a slab of thickness `length` across the whole box, behind the plane x_axis = face; the
// flow crosses the plane along `direction` (+1 or -1 along `axis`). Buffer particles are full
// neighbours of the fluid (kernel support at the plane is complete), and their carried rates are
// zero, so the integrator moves them at their own velocity and keeps their other values; this stage
// sets those values after every step:
// - inlet: velocity from the profile (uniform, or parabolic across the box), pressure extrapolated
//   from the fluid (Shepard average over the fluid neighbours: zero normal gradient, as Tafuni et
//   al. 2018 extrapolate p at a velocity inlet). An inlet particle that crosses the plane becomes
//   fluid and a copy of it enters at the back of the zone, `length` upstream: the inlet lattice
//   advances unchanged.
// - outlet "frozen" (do-nothing): a fluid particle crossing the plane keeps its velocity and
//   pressure; it is removed at the end of the zone.
// - outlet "hybrid" (after Negi, Ramachandran & Haftu 2020): the mean state is frozen as above, but
//   the outgoing acoustic characteristic J = rho0 c0 (u_n - <u_n>) + (p - <p>) of the fluid, with
//   <.> a running time average carried by every fluid particle, is extrapolated into the zone, and
//   the incoming one is set to zero (Lastiwka, Basa & Quinlan 2009): u_n = <u_n> + J/(2 rho0 c0),
//   p = <p> + J/2. A wave leaving the fluid then finds the impedance it travels in and is not
//   reflected, while the mean flow (a wake) passes as through a frozen outlet.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../kernels.hpp"
#include "pair_loop.hpp"
#include "system.hpp"

namespace edacsph {

struct OpenZone {
  enum Kind { kInlet = 1, kOutlet = 2 };
  enum Profile { kUniform = 0, kParabolic = 1 };
  enum Treatment { kFrozen = 0, kHybrid = 1 };
  int kind = kInlet;
  int axis = 0;
  double direction = 1.0;      // +1: the flow goes towards +axis
  double face = 0.0;           // the plane between buffer and fluid
  double length = 0.0;         // buffer thickness, > 0
  int profile = kUniform;      // inlet
  double speed = 0.0;          // inlet: U (uniform) or the centre-line speed (parabolic)
  std::vector<double> lo, hi;  // inlet, parabolic: the extent across (D entries; the axis' unused)
  int treatment = kFrozen;     // outlet
};

struct OpenParams {
  std::vector<OpenZone> zones;
  double rho0 = 1.0, c0 = 1.0;
  double tau = 1.0;                     // time of the running average (hybrid outlets)
  bool average = false;                 // keep the running average (a hybrid outlet exists)
  std::vector<std::string> zero_rates;  // carried rates set to 0 on buffer particles
  bool uhat = false;                    // the scheme has a transport velocity: u^ = u in buffers

  void validate(int dim) const {
    for (const auto& z : zones) {
      if (z.kind != OpenZone::kInlet && z.kind != OpenZone::kOutlet) throw InputError("open zone: unknown kind");
      if (z.axis < 0 || z.axis >= dim) throw InputError("open zone: axis out of range");
      if (z.direction != 1.0 && z.direction != -1.0) throw InputError("open zone: direction must be +1 or -1");
      if (!(z.length > 0.0) || !std::isfinite(z.length) || !std::isfinite(z.face))
        throw InputError("open zone: face and a positive length are required");
      if (z.kind == OpenZone::kInlet && z.profile == OpenZone::kParabolic &&
          (z.lo.size() != static_cast<std::size_t>(dim) || z.hi.size() != static_cast<std::size_t>(dim)))
        throw InputError("open zone: a parabolic profile needs lo and hi of the section");
    }
    if (!(rho0 > 0.0) || !(c0 > 0.0) || !(tau > 0.0)) throw InputError("open boundaries: rho0, c0, tau must be > 0");
    for (const auto& z : zones)
      if (z.kind == OpenZone::kOutlet && z.treatment == OpenZone::kHybrid && !average)
        throw InputError("open boundaries: a hybrid outlet needs the running average (average=True)");
  }
};

// The particles an exchange created and removed (their masses, in index order).
struct OpenExchange {
  std::vector<double> created, removed;
};

namespace eq {
// Inlet velocity along the flow: U, or U prod_a (1 - s_a^2) with s_a = (2 x_a - lo_a - hi_a) /
// (hi_a - lo_a) across every other axis (plane Poiseuille in 2D; its mean is (2/3)^(D-1) U).
template <int D>
inline double inlet_speed(const OpenZone& z, const Vec<D>& x) {
  if (z.profile == OpenZone::kUniform) return z.speed;
  double u = z.speed;
  for (int a = 0; a < D; ++a) {
    if (a == z.axis) continue;
    const double s = (2.0 * x[a] - z.lo[static_cast<std::size_t>(a)] - z.hi[static_cast<std::size_t>(a)]) /
                     (z.hi[static_cast<std::size_t>(a)] - z.lo[static_cast<std::size_t>(a)]);
    u *= std::max(0.0, 1.0 - s * s);
  }
  return u;
}
}  // namespace eq

// Property names of the open boundaries: the zone tag and the running averages.
template <int D>
struct OpenNames {
  static constexpr const char* zone = "ob_zone";
  static constexpr const char* p_mean = "ob_p";
  static constexpr std::array<const char*, 3> u_mean{"ob_u", "ob_v", "ob_w"};
};

// The carried rates of every buffer particle set to zero, right after each rate evaluation: the
// integrator's correction then moves it at its own velocity, x = x0 + dt u0, and keeps its values
// (its own rates, from a support the zone's back truncates, would drive it).
template <int D>
void zero_buffer_rates(System<D>& sys, const OpenParams& P) {
  auto& f = sys.fluid();
  const double* tag = f.data(OpenNames<D>::zone);
  std::vector<double*> rates;
  for (const auto& r : P.zero_rates) rates.push_back(f.data(r));
  for_each_particle(f.size(), [&](std::size_t i) {
    if (tag[i] == 0.0) return;
    for (double* r : rates) r[i] = 0.0;
  });
}

// Buffer values and rates, then the exchange of particles across the planes. Call after a step,
// with the neighbour lists of that step (their numbering is the particles'); dt = 0 at set-up.
template <int D, class K>
OpenExchange apply_open_boundaries(System<D>& sys, const K& kern, const OpenParams& P, double dt) {
  P.validate(D);
  auto& f = sys.fluid();
  const std::size_t n = f.size();
  double* tag = f.data(OpenNames<D>::zone);
  const auto x = f.positions();
  const auto u = f.velocities();
  double* p = f.data("p");
  std::array<double*, D> uh{};
  if (P.uhat) uh = mcols<D>(f, Names<D>::uhat);
  std::vector<double*> rates;
  for (const auto& r : P.zero_rates) rates.push_back(f.data(r));
  std::array<double*, D> um{};
  double* pm = nullptr;
  if (P.average) {
    um = mcols<D>(f, OpenNames<D>::u_mean);
    pm = f.data(OpenNames<D>::p_mean);
  }
  const std::size_t nz = P.zones.size();
  auto zone_of = [&](std::size_t i) -> int {
    const double t = tag[i];
    if (!(t >= 0.0) || t > static_cast<double>(nz) || t != std::floor(t))
      throw InputError("fluid particle " + std::to_string(i) + ": ob_zone " + std::to_string(t) +
                       " is not 0 or the number of a zone");
    return static_cast<int>(t) - 1;
  };
  for (std::size_t i = 0; i < n; ++i) zone_of(i);  // checked once, before any parallel loop

  // 1. running averages of the fluid, <q> += (dt / tau)(q - <q>): first order, exact for steady q
  if (P.average && dt > 0.0) {
    const double w = std::min(1.0, dt / P.tau);
    for_each_particle(n, [&](std::size_t i) {
      if (tag[i] != 0.0) return;
      for (int a = 0; a < D; ++a) um[a][i] += w * (u[a][i] - um[a][i]);
      pm[i] += w * (p[i] - pm[i]);
    });
  }

  // 2. buffer values from the fluid, each row its own (reads fluid rows only, writes buffer rows)
  const Box<D>& box = sys.box();
  const auto xs = f.cpositions();
  // stale lists (rows just exchanged): the buffer keeps its values until the next update
  const bool lists = sys.lists_current();
  const NeighborList none;
  const NeighborList& nl = lists ? sys.ff() : none;
  const double rc = P.rho0 * P.c0;
  for_each_particle(n, [&](std::size_t i) {
    const int k = static_cast<int>(tag[i]) - 1;  // checked above
    if (k < 0) return;
    const OpenZone& z = P.zones[static_cast<std::size_t>(k)];
    const Vec<D> xi = load<D>(xs, i);
    double sw = 0.0, sp = 0.0, sj = 0.0;
    if (lists) {
      for_each_pair(box, nl, i, xi, xs, [&](const Pair<D>& q) {
        const auto j = static_cast<std::size_t>(q.j);
        if (tag[j] != 0.0) return;
        const double wij = kern.W(q.r);
        sw += wij;
        if (z.kind == OpenZone::kInlet) {
          sp += wij * p[j];
        } else if (z.treatment == OpenZone::kHybrid) {
          const int a = z.axis;
          sj += wij * (rc * z.direction * (u[a][j] - um[a][j]) + (p[j] - pm[j]));
        }
      });
    }
    if (z.kind == OpenZone::kInlet) {
      for (int a = 0; a < D; ++a) u[a][i] = 0.0;
      u[z.axis][i] = z.direction * eq::inlet_speed<D>(z, xi);
      if (sw > 0.0) p[i] = sp / sw;
    } else if (z.treatment == OpenZone::kHybrid) {
      const double J = sw > 0.0 ? sj / sw : 0.0;
      for (int a = 0; a < D; ++a) u[a][i] = um[a][i];
      u[z.axis][i] = um[z.axis][i] + z.direction * J / (2.0 * rc);
      p[i] = pm[i] + 0.5 * J;
    }
    if (P.uhat)
      for (int a = 0; a < D; ++a) uh[a][i] = u[a][i];
    if (P.average && z.kind == OpenZone::kInlet) {  // the average of a new fluid particle starts here
      for (int a = 0; a < D; ++a) um[a][i] = u[a][i];
      pm[i] = p[i];
    }
    for (double* r : rates) r[i] = 0.0;
  });

  // 3. the exchange, in index order: inlet particles past their plane become fluid (and a copy
  // enters at the back of the zone), fluid past an outlet plane joins the outlet, outlet particles
  // past the end of their zone leave
  OpenExchange ex;
  std::vector<std::int64_t> rows;
  rows.reserve(n);
  std::vector<std::int64_t> spawn;
  std::vector<int> spawn_zone;
  const double* m = f.data("m");
  for (std::size_t i = 0; i < n; ++i) {
    const int k = zone_of(i);
    if (k < 0) {
      for (std::size_t q = 0; q < nz; ++q) {
        const OpenZone& z = P.zones[q];
        if (z.kind == OpenZone::kOutlet && z.direction * (x[z.axis][i] - z.face) >= 0.0) {
          tag[i] = static_cast<double>(q + 1);
          for (double* r : rates) r[i] = 0.0;
          if (P.uhat)
            for (int a = 0; a < D; ++a) uh[a][i] = u[a][i];
          break;
        }
      }
      rows.push_back(static_cast<std::int64_t>(i));
      continue;
    }
    const OpenZone& z = P.zones[static_cast<std::size_t>(k)];
    const double depth = z.direction * (x[z.axis][i] - z.face);  // < 0 inside an inlet
    if (z.kind == OpenZone::kInlet && depth >= 0.0) {
      tag[i] = 0.0;
      spawn.push_back(static_cast<std::int64_t>(i));
      spawn_zone.push_back(k);
      ex.created.push_back(m[i]);
    } else if (z.kind == OpenZone::kOutlet && depth >= z.length) {
      ex.removed.push_back(m[i]);
      continue;
    }
    rows.push_back(static_cast<std::int64_t>(i));
  }
  if (spawn.empty() && rows.size() == n) return ex;
  const std::size_t kept = rows.size();
  rows.insert(rows.end(), spawn.begin(), spawn.end());
  sys.replace_fluid_rows(rows.data(), rows.size());
  double* t2 = f.data(OpenNames<D>::zone);
  for (std::size_t s = 0; s < spawn.size(); ++s) {
    const OpenZone& z = P.zones[static_cast<std::size_t>(spawn_zone[s])];
    const std::size_t k = kept + s;
    f.data(ParticleArray<D>::position_names[static_cast<std::size_t>(z.axis)])[k] -= z.direction * z.length;
    t2[k] = static_cast<double>(spawn_zone[s] + 1);
  }
  return ex;
}

}  // namespace edacsph
