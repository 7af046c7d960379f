// The rate driver: a scheme's rates are a list of pair terms (pair_term.hpp) run by run_terms over
// every fluid particle's fluid and wall rows, written once for every scheme.
//
// Per destination i: the terms' begin(), then the fluid row in one vectorised loop (row_simd) that
// evaluates every term for every entry and assembles the entry's contributions into per-entry
// buffers, the same for the wall row, then the sums (LaneSums, an order fixed by the rows: bitwise
// identical results for any thread count) into the output columns:
//   momentum   au, av[, aw]            (+ the body force g)
//   transport  auhat, avhat[, awhat]
//   XSPH       u_xsph, v_xsph[, w_xsph]
//   scalars    ap, arho
// only those some term of the list adds to. The per-particle factors the terms ask for are formed
// first, once per particle (work arrays of the system), in the same parallel region.
#pragma once

#include <algorithm>
#include <array>
#include <tuple>
#include <type_traits>
#include <utility>

#include "../equations/tensile_correction.hpp"
#include "../parallel.hpp"
#include "pair_term.hpp"
#include "system.hpp"

namespace edacsph {

// What the driver takes besides the terms: the regulariser of 1/(r^2 + eta2) and the body force.
template <int D>
struct RateSetup {
  double eta2 = 0.0;
  Vec<D> g = Vec<D>::Zero();
};

namespace detail {

template <class... T>
constexpr unsigned outputs_of(bool wall) {
  return (0u | ... | ((!wall || T::kWallSources) ? T::kOutputs : 0u));
}
template <class Tuple>
struct TupleTerms;
template <class... T>
struct TupleTerms<std::tuple<T...>> {
  static constexpr unsigned wall_outputs = outputs_of<T...>(true), factors = (0u | ... | T::kFactors);
};

// The layout of the per-entry buffers and sums: momentum, transport, XSPH (D fields each), ap,
// arho (one each), those present only.
template <int D, unsigned O>
struct FieldLayout {
  static constexpr bool mom = (O & out::kMomentum) != 0, tr = (O & out::kTransport) != 0, xs = (O & out::kXsph) != 0,
                        ap = (O & out::kPressureRate) != 0, arho = (O & out::kDensityRate) != 0;
  static constexpr int kMom = 0, kTr = mom ? D : 0, kX = kTr + (tr ? D : 0), kAp = kX + (xs ? D : 0),
                       kArho = kAp + (ap ? 1 : 0), n = kArho + (arho ? 1 : 0);
};

// Per-particle factors of one array (n particles) into work arrays first .. first + 4 of sys.
template <int D>
struct FactorColumns {
  double *ir = nullptr, *mr = nullptr, *pr = nullptr, *V2 = nullptr, *R = nullptr;
};

template <unsigned F, int D>
FactorColumns<D> factor_columns(System<D>& sys, std::size_t first, std::size_t n) {
  FactorColumns<D> c;
  if constexpr ((F & (factor::kInvRho | factor::kMRho | factor::kPRho2)) != 0) c.ir = sys.work(first, n).data();
  if constexpr ((F & factor::kMRho) != 0) c.mr = sys.work(first + 1, n).data();
  if constexpr ((F & factor::kPRho2) != 0) c.pr = sys.work(first + 2, n).data();
  if constexpr ((F & factor::kV2) != 0) c.V2 = sys.work(first + 3, n).data();
  if constexpr ((F & factor::kTensileR) != 0) c.R = sys.work(first + 4, n).data();
  return c;
}

// Factors of particle j; shared by every scheme: 1/rho, m/rho, p/rho^2, V^2 and R.
template <unsigned F, int D>
inline void compute_factors(const FactorColumns<D>& c, const Source<D>& s, const double* sigma, std::size_t j) {
  if constexpr ((F & (factor::kInvRho | factor::kMRho | factor::kPRho2)) != 0) c.ir[j] = 1.0 / s.rho[j];
  if constexpr ((F & factor::kMRho) != 0) c.mr[j] = s.m[j] * c.ir[j];
  if constexpr ((F & factor::kPRho2) != 0) c.pr[j] = s.p[j] * c.ir[j] * c.ir[j];
  if constexpr ((F & factor::kV2) != 0) {
    const double V = 1.0 / sigma[j];
    c.V2[j] = V * V;
  }
  if constexpr ((F & factor::kTensileR) != 0) c.R[j] = eq::tensile_R(s.p[j], s.rho[j]);
}

template <unsigned F, int D>
Source<D> source_of(const ParticleArray<D>& a, bool fluid, const FactorColumns<D>& c) {
  using PA = ParticleArray<D>;
  Source<D> s;
  s.m = a.data("m");
  s.rho = a.data("rho");
  s.p = a.data("p");
  if constexpr ((F & factor::kSoundSpeed) != 0) s.cs = a.data("cs");
  s.u = cols<D>(a, PA::velocity_names);
  s.uv = fluid ? s.u : cols<D>(a, Names<D>::ghost);
  if constexpr ((F & factor::kUhat) != 0)
    if (fluid) s.uhat = cols<D>(a, Names<D>::uhat);
  if constexpr ((F & factor::kWallNormal) != 0)
    if (!fluid) s.n = cols<D>(a, Names<D>::normal);
  s.inv_rho = c.ir;
  s.m_rho = c.mr;
  s.p_rho2 = c.pr;
  s.V2 = c.V2;
  s.R = c.R;
  return s;
}

// One term's pair function, for the sources it acts on; PRESSURE: only the terms force forms
// replace (ReplacedInForces: the pressure terms, and any other term with a force form).
template <bool PRESSURE, class T, class Q, class S>
EDACSPH_INLINE inline void apply_term(const T& term, const Q& q, const S& st, Entry& e) {
  if constexpr ((Q::fluid || T::kWallSources) && (!PRESSURE || ReplacedInForces<T>::value)) pair_term(term, q, st, e);
}

// Evaluate every term for one entry and write the entry's assembled contributions at t.
// PRESSURE: the momentum of the replaced terms alone (wall forces, System::capture_wall_forces).
template <int D, unsigned O, class L, bool PRESSURE = false, class Q, class Terms, class States, std::size_t... I>
EDACSPH_INLINE inline void entry_terms(const Q& q, const Terms& terms, const States& st, double* const* F,
                                       std::size_t t, std::index_sequence<I...>) {
  Entry e;
  (apply_term<PRESSURE>(std::get<I>(terms), q, std::get<I>(st), e), ...);
  if constexpr (L::mom) {
    constexpr bool S = (O & out::kGradW) != 0, V = (O & out::kVelocity) != 0, R = (O & out::kRaw) != 0;
    // one component: s g + v dv [+ raw] (scalars, not arrays: GCC vectorises no loop with an aggregate in it)
    auto mom = [&](double g, double dv, double raw) EDACSPH_INLINE {
      double m = 0.0;
      if constexpr (S && V)
        m = e.s * g + e.v * dv;
      else if constexpr (S)
        m = e.s * g;
      else if constexpr (V)
        m = e.v * dv;
      if constexpr (R) m = m + raw;
      (void)g, (void)dv, (void)raw;
      return m;
    };
    F[L::kMom][t] = mom(q.g0, q.dv0, e.raw0);
    F[L::kMom + 1][t] = mom(q.g1, q.dv1, e.raw1);
    if constexpr (D == 3) F[L::kMom + 2][t] = mom(q.g2, q.dv2, e.raw2);
  }
  if constexpr (L::tr) {
    F[L::kTr][t] = (O & out::kTransport) ? e.b * q.g0 : 0.0;
    F[L::kTr + 1][t] = (O & out::kTransport) ? e.b * q.g1 : 0.0;
    if constexpr (D == 3) F[L::kTr + 2][t] = (O & out::kTransport) ? e.b * q.g2 : 0.0;
  }
  if constexpr (L::xs) {
    F[L::kX][t] = (O & out::kXsph) ? e.x * q.du0 : 0.0;
    F[L::kX + 1][t] = (O & out::kXsph) ? e.x * q.du1 : 0.0;
    if constexpr (D == 3) F[L::kX + 2][t] = (O & out::kXsph) ? e.x * q.du2 : 0.0;
  }
  if constexpr (L::ap) F[L::kAp][t] = (O & out::kPressureRate) ? e.ap : 0.0;
  if constexpr (L::arho) F[L::kArho][t] = (O & out::kDensityRate) ? e.arho : 0.0;
}

}  // namespace detail

// Run the terms over every fluid particle's fluid and wall rows (no self term: the particle itself
// is left out of its fluid row's sums) and write the outputs they add to.
template <int D, class K, class... T>
void run_terms(System<D>& sys, const K& kern, const RateSetup<D>& setup, const std::tuple<T...>& terms) {
  constexpr unsigned OF = detail::outputs_of<T...>(false), OW = detail::outputs_of<T...>(true);
  // the terms of the forces on walls (pressure part, rest), when some term's own pairs are not it
  const auto fterms = std::apply([](const auto&... t) { return std::tuple_cat(force_terms_of<true>(t)...); }, terms);
  const auto vterms = std::apply([](const auto&... t) { return std::tuple_cat(force_terms_of<false>(t)...); }, terms);
  using FT = detail::TupleTerms<std::decay_t<decltype(fterms)>>;
  using VT = detail::TupleTerms<std::decay_t<decltype(vterms)>>;
  constexpr bool kForceForm = (detail::HasOwnForceForm<T>::value || ...);
  constexpr unsigned FAC = (0u | ... | T::kFactors) | (kForceForm ? FT::factors | VT::factors : 0u);
  using L = detail::FieldLayout<D, OF>;
  static_assert(L::n > 0, "run_terms: the terms add to no output");
  static_assert(!kForceForm || ((FT::wall_outputs | VT::wall_outputs) & ~out::kMomentum) == 0,
                "force forms add to momentum only");
  constexpr auto seq = std::index_sequence_for<T...>{};

  auto& f = sys.fluid();
  const Box<D>& box = sys.box();
  const bool walls = sys.has_wall();
  const std::size_t nf = f.size(), nw = walls ? sys.wall().size() : 0;
  const ParticleArray<D>& w = walls ? sys.wall() : f;
  const auto fcf = detail::factor_columns<FAC>(sys, 0, nf);
  const auto fcw = detail::factor_columns<FAC>(sys, 5, nw);
  const Source<D> sf = detail::source_of<FAC>(f, true, fcf);
  const Source<D> sw = walls ? detail::source_of<FAC>(w, false, fcw) : sf;
  const double* sigf = (FAC & factor::kV2) ? f.data("sigma") : nullptr;
  const double* sigw = ((FAC & factor::kV2) && walls) ? w.data("sigma") : nullptr;
  const auto xf = f.cpositions();
  const auto xw = w.cpositions();
  const double eta2 = setup.eta2;

  std::array<double*, D> au{}, ah{}, dx{};
  double *ap = nullptr, *arho = nullptr;
  if constexpr (L::mom) au = mcols<D>(f, Names<D>::acc);
  if constexpr (L::tr) ah = mcols<D>(f, Names<D>::transport);
  if constexpr (L::xs) dx = mcols<D>(f, Names<D>::xsph);
  if constexpr (L::ap) ap = f.data("ap");
  if constexpr (L::arho) arho = f.data("arho");
  const std::array<double, D> g = [&] {
    std::array<double, D> v{};
    for (int a = 0; a < D; ++a) v[a] = setup.g[a];
    return v;
  }();

  // One pair's view, for the fluid (FL) or the wall sources.
  auto view = [&](auto fl, const Source<D>& s, const Dest<D>& d, std::size_t j, double x0, double x1, double x2,
                  double r2, double r) EDACSPH_INLINE {
    constexpr bool FL = decltype(fl)::value;
    const double Fr = kern.F(r);  // grad_i W_ij = Fr x_ij
    const double uj0 = s.u[0][j], uj1 = s.u[1][j], uj2 = s.u[D - 1][j];
    double uv0 = uj0, uv1 = uj1, uv2 = uj2;
    if constexpr (!FL) uv0 = s.uv[0][j], uv1 = s.uv[1][j], uv2 = s.uv[D - 1][j];
    return PairView<D, K, FL>{kern,       s,          d,          j,          x0,
                              x1,         x2,         r2,         r,          Fr,
                              Fr * r2,    Fr * x0,    Fr * x1,    Fr * x2,    1.0 / (r2 + eta2),
                              d.u0 - uj0, d.u1 - uj1, d.u2 - uj2, d.u0 - uv0, d.u1 - uv1,
                              d.u2 - uv2};
  };
  // One entry of a row, for the fluid (FL) or the wall sources; PRESSURE: the pressure terms only.
  auto entry = [&](auto fl, auto pressure, const Source<D>& s, const Dest<D>& d, const auto& st, double* const* F,
                   std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
    constexpr bool FL = decltype(fl)::value;
    const auto q = view(fl, s, d, j, x0, x1, x2, r2, r);
    detail::entry_terms<D, FL ? OF : OW, L, decltype(pressure)::value>(q, terms, st, F, t, seq);
  };
  // One wall entry of force-form terms ft (fst: their States; O: their wall outputs).
  auto force_entry = [&](auto O, const auto& ft, const Dest<D>& d, const auto& fst, double* const* F, std::size_t t,
                         std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
    const auto q = view(std::false_type{}, sw, d, j, x0, x1, x2, r2, r);
    detail::entry_terms<D, decltype(O)::value, L>(
        q, ft, fst, F, t, std::make_index_sequence<std::tuple_size_v<std::decay_t<decltype(ft)>>>{});
  };

  const NeighborList& ff = sys.ff();
  const NeighborList& fw = sys.fw();
  // Wall forces (System::capture_wall_forces): the wall row's momentum entries times m_i, in full,
  // then again with the pressure terms alone (a second pass over the row, only when capturing).
  // With a force form (pair_term.hpp), the pressure part is a third pass of the force-form terms,
  // and the total is the rest plus that pressure part.
  const bool capture = walls && sys.capturing_wall_forces();
  if (capture) sys.prepare_pair_forces();
  std::array<double*, 2 * D> pf{};
  if (capture)
    for (int k = 0; k < 2 * D; ++k) pf[k] = sys.pair_force(k);
  auto capture_row = [&](double* const* F, const PaddedRow& rw, std::size_t i, double mi, auto&& pressure_pass,
                         auto&& force_pass, auto&& rest_pass) {
    const std::size_t e0 = static_cast<std::size_t>(fw.offsets[i]);
    for (int a = 0; a < D; ++a)
      for (std::size_t t = 0; t < rw.n; ++t) pf[a][e0 + t] = mi * F[L::kMom + a][t];
    pressure_pass();
    if constexpr (kForceForm) {
      for (int a = 0; a < D; ++a)
        for (std::size_t t = 0; t < rw.n; ++t) pf[a][e0 + t] -= mi * F[L::kMom + a][t];
      force_pass();
      for (int a = 0; a < D; ++a)
        for (std::size_t t = 0; t < rw.n; ++t) {
          const double fp = mi * F[L::kMom + a][t];
          pf[a][e0 + t] += fp;
          pf[D + a][e0 + t] = fp;
        }
      if constexpr (std::tuple_size_v<std::decay_t<decltype(vterms)>> > 0) {
        rest_pass();
        for (int a = 0; a < D; ++a)
          for (std::size_t t = 0; t < rw.n; ++t) pf[a][e0 + t] += mi * F[L::kMom + a][t];
      }
    } else {
      (void)force_pass, (void)rest_pass;
      for (int a = 0; a < D; ++a)
        for (std::size_t t = 0; t < rw.n; ++t) pf[D + a][e0 + t] = mi * F[L::kMom + a][t];
    }
  };
  // A wall row of force-form terms ft (wall outputs O) into F.
  auto force_row = [&](const auto& ft, auto O, double* const* F, const PaddedRow& rw, const Vec<D>& xi,
                       const Dest<D>& d, const RowContext<D>& ctx) {
    if constexpr (kForceForm) {
      const auto fst = std::apply([&](const auto&... t) { return std::make_tuple(begin_term(t, d, ctx)...); }, ft);
      // d and fst by value: see the rows' loops below
      row_simd(box, rw, xi, xw,
               [&, d, fst](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r)
                   EDACSPH_INLINE { force_entry(O, ft, d, fst, F, t, j, x0, x1, x2, r2, r); });
    } else {
      (void)ft, (void)O, (void)F, (void)rw, (void)xi, (void)d, (void)ctx;
    }
  };
  // Rows by blocks of 64, shared out by affinity with stealing (AffineBlocks, parallel.hpp) rather
  // than split statically, which makes every call wait for the slower thread.
  constexpr std::size_t kRowBlock = 64;
  AffineBlocks blocks(static_cast<std::int64_t>((nf + kRowBlock - 1) / kRowBlock));
#pragma omp parallel
  {
    if constexpr ((FAC & (factor::kInvRho | factor::kMRho | factor::kPRho2 | factor::kV2 | factor::kTensileR)) != 0) {
#pragma omp for schedule(static)
      for (std::int64_t j = 0; j < static_cast<std::int64_t>(nf); ++j)
        detail::compute_factors<FAC>(fcf, sf, sigf, static_cast<std::size_t>(j));
#pragma omp for schedule(static)
      for (std::int64_t j = 0; j < static_cast<std::int64_t>(nw); ++j)
        detail::compute_factors<FAC>(fcw, sw, sigw, static_cast<std::size_t>(j));
    }
    RowScratch& rs = thread_row_scratch();
    blocks.run([&](std::int64_t blk) {
      const std::size_t i0 = static_cast<std::size_t>(blk) * kRowBlock, i1 = std::min(nf, i0 + kRowBlock);
      for (std::size_t i = i0; i < i1; ++i) {
        const auto nbr = fluid_wall_rows<L::n>(rs, ff, fw, walls, i);
        const PaddedRow &rf = nbr.fluid, &rw = nbr.wall;
        double* const* F = nbr.F();
        const Vec<D> xi = load<D>(xf, i);
        Dest<D> d;
        d.i = i;
        d.u0 = sf.u[0][i], d.u1 = sf.u[1][i], d.u2 = sf.u[D - 1][i];
        d.rho = sf.rho[i], d.p = sf.p[i], d.inv_m = 1.0 / sf.m[i];
        if constexpr ((FAC & (factor::kInvRho | factor::kMRho | factor::kPRho2)) != 0) d.inv_rho = sf.inv_rho[i];
        if constexpr ((FAC & factor::kPRho2) != 0) d.p_rho2 = sf.p_rho2[i];
        if constexpr ((FAC & factor::kV2) != 0) d.V2 = sf.V2[i];
        if constexpr ((FAC & factor::kTensileR) != 0) d.R = sf.R[i];
        if constexpr ((FAC & factor::kSoundSpeed) != 0) d.c = sf.cs[i];
        const RowContext<D> ctx{sf, sw, rf, rw, F[L::n - 1]};
        const auto st = std::apply([&](const auto&... t) { return std::make_tuple(begin_term(t, d, ctx)...); }, terms);

        // Every row loop takes d and st (and force_row its fst) by value. Captured by reference,
        // they are locals whose address escapes as soon as one of the row loops below is not
        // inlined (the compiler's choice, which changes with the length of the term list); the
        // loop's stores to F may then alias them, GCC reloads their fields on every iteration
        // (partial redundancy elimination puts the loads in the loop's latch), and a non-empty
        // latch is a loop it does not if-convert, hence does not vectorise: the rows run scalar.
        // A copy in the closure is a local of its own, whose address never escapes where the
        // loop is inlined, so its fields are read once before the loop.
        LaneSums<L::n> sums;
        row_simd(
            box, rf, xi, xf,
            [&, d, st](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r)
                EDACSPH_INLINE { entry(std::true_type{}, std::false_type{}, sf, d, st, F, t, j, x0, x1, x2, r2, r); });
        sums.add(F, rf, static_cast<std::int64_t>(i));  // no self term in any rate
        if (walls) {
          row_simd(box, rw, xi, xw,
                   [&, d, st](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r)
                       EDACSPH_INLINE {
                         entry(std::false_type{}, std::false_type{}, sw, d, st, F, t, j, x0, x1, x2, r2, r);
                       });
          sums.add(F, rw);
          if constexpr (L::mom)
            if (capture)
              capture_row(
                  F, rw, i, sf.m[i],
                  [&] {
                    row_simd(box, rw, xi, xw,
                             [&, d, st](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2,
                                        double r) EDACSPH_INLINE {
                               entry(std::false_type{}, std::true_type{}, sw, d, st, F, t, j, x0, x1, x2, r2, r);
                             });
                  },
                  [&] { force_row(fterms, std::integral_constant<unsigned, FT::wall_outputs>{}, F, rw, xi, d, ctx); },
                  [&] { force_row(vterms, std::integral_constant<unsigned, VT::wall_outputs>{}, F, rw, xi, d, ctx); });
        }
        if constexpr (L::mom)
          for (int a = 0; a < D; ++a) au[a][i] = sums.total(L::kMom + a) + g[a];
        if constexpr (L::tr)
          for (int a = 0; a < D; ++a) ah[a][i] = sums.total(L::kTr + a);
        if constexpr (L::xs)
          for (int a = 0; a < D; ++a) dx[a][i] = sums.total(L::kX + a);
        if constexpr (L::ap) ap[i] = sums.total(L::kAp);
        if constexpr (L::arho) arho[i] = sums.total(L::kArho);
      }
    });
  }
  if (capture) sys.pair_forces_done();
}

// Call f(std::bool_constant<b>...) for run-time flags b...: the one place a scheme's compile-time
// options (terms present or absent) are chosen from run-time values.
template <class F>
void with_flags(F&& f) {
  f();
}
template <class F, class... B>
void with_flags(F&& f, bool b, B... rest) {
  if (b)
    with_flags([&](auto... c) { f(std::true_type{}, c...); }, rest...);
  else
    with_flags([&](auto... c) { f(std::false_type{}, c...); }, rest...);
}

// The terms t... when On, else none: a scheme's term list is a concatenation (std::tuple_cat).
template <bool On, class... T>
auto term_if(const T&... t) {
  if constexpr (On)
    return std::tuple<T...>(t...);
  else
    return std::tuple<>();
}

}  // namespace edacsph
