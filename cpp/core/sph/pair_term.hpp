// What a pair term is, as the rate driver (rate_driver.hpp) runs it.
//
// A term is a small struct: its parameters, the per-particle factors it reads (kFactors), the
// contributions it adds (kOutputs), whether it acts on wall sources too (kWallSources), and
//   template <class Q> void pair(const Q& q, [const State& st,] Entry& e) const
//       once per entry of the destination's rows: adds to the fields of e it declared;
//   auto begin(const Dest<D>& d, const RowContext<D>& c) const        (optional)
//       once per destination: the destination's own values the term needs (its State, passed
//       to pair as st), or a per-destination set-up such as an average over the rows.
// q is a PairView: the pair's geometry, the source j and the destination, with Q::fluid telling a
// fluid source from a wall one at compile time.
//
// Forces on walls (System::capture_wall_forces) split the momentum a wall gives the fluid into its
// pressure part and the rest. The pressure part is that of the pressure terms: those adding to
// grad W, or declaring kPressureTerm = true. A term whose wall pairs are not the physical force
// (a shifted or difference-form pressure gradient, which a uniform pressure leaves at zero; a
// viscous operator less the linear part of the velocity, which a wall's shear leaves at zero)
// names the term that is, `force_form()`, and the wall forces take that term's share from it.
//
// The driver assembles an entry's contributions per output as a fixed expression,
//   momentum   s grad_i W_ij + v (u_i - uv_j) [+ raw]      (uv: the ghost velocity of a wall)
//   transport  b grad_i W_ij
//   XSPH       x (u_i - u_j)
//   scalars    ap, arho as they are
// so that every term of a coefficient adds to it in the term list's order. Every field of an Entry
// starts at -0.0, the identity of floating-point addition: the first term's value passes through
// unchanged (the compiler drops the addition), and a scheme's rates round as one expression
// written out by hand would.
#pragma once

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include "../equations/interparticle.hpp"
#include "pair_loop.hpp"

namespace edacsph {

// The contributions a term adds to (Entry's fields).
namespace out {
constexpr unsigned kGradW = 1u;          // Entry::s, coefficient of grad_i W_ij in du_i/dt
constexpr unsigned kVelocity = 2u;       // Entry::v, coefficient of u_i - uv_j in du_i/dt
constexpr unsigned kRaw = 4u;            // Entry::raw0..2, added to du_i/dt as they are
constexpr unsigned kTransport = 8u;      // Entry::b, coefficient of grad_i W_ij in the transport acceleration
constexpr unsigned kXsph = 16u;          // Entry::x, coefficient of u_i - u_j in the XSPH correction
constexpr unsigned kPressureRate = 32u;  // Entry::ap, dp_i/dt
constexpr unsigned kDensityRate = 64u;   // Entry::arho, drho_i/dt
constexpr unsigned kMomentum = kGradW | kVelocity | kRaw;
}  // namespace out

// Per-particle factors, computed once per particle by the driver (for fluid and walls) so that a
// pair divides by no particle property.
namespace factor {
constexpr unsigned kInvRho = 1u;        // 1/rho
constexpr unsigned kMRho = 2u;          // m/rho = m (1/rho)
constexpr unsigned kPRho2 = 4u;         // p/rho^2 = p (1/rho) (1/rho)
constexpr unsigned kV2 = 8u;            // V^2 = (1/sigma)^2 (number-density volume)
constexpr unsigned kTensileR = 16u;     // Monaghan's R (tensile_correction.hpp)
constexpr unsigned kSoundSpeed = 32u;   // the column cs
constexpr unsigned kUhat = 64u;         // the transport velocity columns (fluid only)
constexpr unsigned kWallNormal = 128u;  // the wall normals nx, ny[, nz] (walls only; equations/wall_impact.hpp)
}  // namespace factor

// One pair's contributions (see above).
struct Entry {
  double s = -0.0, v = -0.0, raw0 = -0.0, raw1 = -0.0, raw2 = -0.0, b = -0.0, x = -0.0, ap = -0.0, arho = -0.0;
};

// A source array as the terms read it: columns and the factors of the driver (null when no term
// asked for them). uv is the velocity of the viscous terms: u for the fluid, the ghost velocity
// for walls; n the unit wall normal (walls, when a term asks for it).
template <int D>
struct Source {
  const double *m = nullptr, *rho = nullptr, *p = nullptr, *cs = nullptr;
  std::array<const double*, D> u{}, uv{}, uhat{}, n{};
  const double *inv_rho = nullptr, *m_rho = nullptr, *p_rho2 = nullptr, *V2 = nullptr, *R = nullptr;
};

// The destination (a fluid particle) as scalars, loaded once per row (u2 = u1 in 2D, unused).
template <int D>
struct Dest {
  std::size_t i = 0;
  double u0 = 0.0, u1 = 0.0, u2 = 0.0, rho = 0.0, p = 0.0, inv_m = 0.0;
  double inv_rho = 0.0, p_rho2 = 0.0, V2 = 0.0, R = 0.0, c = 0.0;
};

// What a term's begin() may look at besides the destination: the sources and the padded rows
// (a term such as the average pressure sums over them), and a scratch buffer with room for
// either row (overwritten by the pair loop afterwards).
template <int D>
struct RowContext {
  const Source<D>& fluid;
  const Source<D>& wall;
  const PaddedRow& rf;
  const PaddedRow& rw;
  double* buf;
};

// One entry of a row: x_ij = (x0, x1, x2) (x2 = 0 in 2D), r^2, r; grad_i W_ij = Fr x_ij = (g0, g1,
// g2), Fij = x_ij . grad_i W_ij; ir2 = 1/(r^2 + eta2); du = u_i - u_j, dv = u_i - uv_j.
template <int D, class K, bool FLUID>
struct PairView {
  static constexpr bool fluid = FLUID;  // the source is a fluid particle (else a wall particle)
  static constexpr int dim = D;
  const K& kern;
  const Source<D>& s;
  const Dest<D>& d;
  std::size_t j;
  double x0, x1, x2, r2, r, Fr, Fij, g0, g1, g2, ir2, du0, du1, du2, dv0, dv1, dv2;

  EDACSPH_INLINE double mj() const { return s.m[j]; }
  EDACSPH_INLINE double rhoj() const { return s.rho[j]; }
  EDACSPH_INLINE double pj() const { return s.p[j]; }
  // 1/(rho_i + rho_j)
  EDACSPH_INLINE double inv_rho_sum() const { return 1.0 / (d.rho + s.rho[j]); }
  // u_ij . grad_i W_ij and u_ij . x_ij
  EDACSPH_INLINE double du_dot_g() const { return D == 3 ? du0 * g0 + du1 * g1 + du2 * g2 : du0 * g0 + du1 * g1; }
  EDACSPH_INLINE double du_dot_x() const { return D == 3 ? du0 * x0 + du1 * x1 + du2 * x2 : du0 * x0 + du1 * x1; }
  // X_ij = (V_i^2 + V_j^2)/m_i of the number-density terms (equations/interparticle.hpp)
  EDACSPH_INLINE double volume_factor() const { return eq::ipa_volume_factor(d.V2, s.V2[j], d.inv_m); }
  // the inter-particle average 2 k rho_i rho_j/(rho_i + rho_j) from 2 k rho_i (TwoKRho)
  EDACSPH_INLINE double ipa_average(double two_k_rhoi) const {
    return eq::ipa_coefficient(two_k_rhoi, s.rho[j] * inv_rho_sum());
  }
};

// The State of a term without begin().
struct NoState {};

// The State of an inter-particle averaged coefficient k (viscosity, EDAC diffusion): 2 k rho_i.
struct TwoKRho {
  double v;
};
template <int D>
EDACSPH_INLINE inline TwoKRho two_k_rho(double k, const Dest<D>& d) {
  return {2.0 * k * d.rho};
}

namespace detail {
template <class T, class D, class C, class = void>
struct HasBegin : std::false_type {};
template <class T, class D, class C>
struct HasBegin<
    T, D, C, std::void_t<decltype(std::declval<const T&>().begin(std::declval<const D&>(), std::declval<const C&>()))>>
    : std::true_type {};
}  // namespace detail

namespace detail {
template <class T, class = void>
struct IsPressureTerm : std::bool_constant<(T::kOutputs & out::kGradW) != 0> {};
template <class T>
struct IsPressureTerm<T, std::void_t<decltype(T::kPressureTerm)>> : std::bool_constant<T::kPressureTerm> {};
template <class T, class = void>
struct HasForceForm : std::false_type {};
template <class T>
struct HasForceForm<T, std::void_t<decltype(std::declval<const T&>().force_form())>> : std::true_type {};
// a force form other than the term itself
template <class T, bool = HasForceForm<T>::value>
struct HasOwnForceForm : std::false_type {};
template <class T>
struct HasOwnForceForm<T, true>
    : std::bool_constant<!std::is_same_v<std::decay_t<decltype(std::declval<const T&>().force_form())>, T>> {};
}  // namespace detail

namespace detail {
// the terms a force form replaces in the wall forces: the pressure terms, and those with a force form
template <class T>
struct ReplacedInForces : std::bool_constant<IsPressureTerm<T>::value || HasOwnForceForm<T>::value> {};
}  // namespace detail

// The terms that give a term's share of the force on walls, for the pressure part (PRESSURE) or
// the rest: its force_form(), itself for another pressure term, none for the rest.
template <bool PRESSURE, class T>
auto force_terms_of(const T& t) {
  if constexpr (detail::IsPressureTerm<T>::value != PRESSURE)
    return std::tuple<>();
  else if constexpr (detail::HasForceForm<T>::value)
    return std::make_tuple(t.force_form());
  else if constexpr (PRESSURE)
    return std::make_tuple(t);
  else
    return std::tuple<>();
}

// A term's State for destination d: its begin(d, c), or NoState.
template <class T, int D>
EDACSPH_INLINE inline auto begin_term(const T& t, const Dest<D>& d, const RowContext<D>& c) {
  if constexpr (detail::HasBegin<T, Dest<D>, RowContext<D>>::value)
    return t.begin(d, c);
  else
    return NoState{};
}

// A term's pair function, with its State when it has one.
template <class T, class Q, class S>
EDACSPH_INLINE inline void pair_term(const T& t, const Q& q, const S& st, Entry& e) {
  if constexpr (std::is_same_v<S, NoState>)
    t.pair(q, e);
  else
    t.pair(q, st, e);
}

}  // namespace edacsph
