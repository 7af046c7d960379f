// Momentum with transport velocity, shared by EDAC-TV (Ramachandran & Puri 2019, section 3.2) and
// TVF (Adami, Hu & Adams 2013): number-density pressure gradient with inter-particle averaged
// pressure (optionally minus the local average pressure), artificial stress, inter-particle
// averaged viscosity, background-pressure acceleration of the transport velocity; and, for EDAC,
// the pressure rate. One fused gather over fluid and wall neighbours.
#pragma once

#include "../equations/edac.hpp"
#include "../equations/interparticle.hpp"
#include "../equations/momentum.hpp"
#include "../equations/transport_velocity.hpp"
#include "../equations/viscosity.hpp"
#include "../sph/system.hpp"

namespace edacsph {

template <int D>
struct TvNames {
  static constexpr std::array<const char*, 3> uhat{"uhat", "vhat", "what"};
  static constexpr std::array<const char*, 3> ahat{"auhat", "avhat", "awhat"};
};

template <int D>
struct TvParams {
  double c0 = 10.0, nu = 0.0, nu_edac = 0.0, eta2 = 0.0, pb = 0.0;
  bool subtract_average = false;  // EDAC-TV: p - p_avg in the pressure gradient (p_avg found and kept in pavg)
  bool edac = false;              // also compute the EDAC pressure rate ap
  Vec<D> g = Vec<D>::Zero();
};

// p_avg_i = unweighted mean of p_j over every neighbour within the support, self and walls included
// (fluid row rf, wall row rw; summed in LaneSums' order; buf: room for either padded row).
inline double average_pressure_of(const PaddedRow& rf, const PaddedRow& rw, const double* p, const double* pw,
                                  double* buf) {
  LaneSums<1> s;
  add_gathered(s, rf, p, buf);
  add_gathered(s, rw, pw, buf);
  const std::size_t cnt = rf.n + rw.n;
  return cnt > 0 ? s.total(0) / static_cast<double>(cnt) : 0.0;
}

template <int D>
void average_pressure(System<D>& sys) {
  auto& f = sys.fluid();
  const double* p = f.data("p");
  double* pavg = f.data("pavg");
  const bool walls = sys.has_wall();
  const double* pw = walls ? sys.wall().data("p") : p;
  for_each_particle_rows(f.size(), [&](std::size_t i, RowScratch& rs) {
    const auto nbr = fluid_wall_rows<1>(rs, sys.ff(), sys.fw(), walls, i);
    pavg[i] = average_pressure_of(nbr.fluid, nbr.wall, p, pw, nbr.fields[0]);
  });
}

template <int D, class K>
void tv_rates(System<D>& sys, const K& kern, const TvParams<D>& P) {
  using PA = ParticleArray<D>;
  auto& f = sys.fluid();
  const Box<D>& box = sys.box();
  const auto xf = f.cpositions();
  const auto uf = cols<D>(f, PA::velocity_names);
  const auto uh = cols<D>(f, TvNames<D>::uhat);
  const double* m = f.data("m");
  const double* rho = f.data("rho");
  const double* p = f.data("p");
  const double* sig = f.data("sigma");
  double* pavg = P.subtract_average ? f.data("pavg") : nullptr;
  const auto au = mcols<D>(f, Names<D>::acc);
  const auto ah = mcols<D>(f, TvNames<D>::ahat);
  double* ap = P.edac ? f.data("ap") : nullptr;

  const bool walls = sys.has_wall();
  const PA& w = walls ? sys.wall() : f;
  const auto xw = w.cpositions();
  const auto uw = cols<D>(w, PA::velocity_names);
  const auto ugw = walls ? cols<D>(w, Names<D>::ghost) : uw;
  const double* rhow = w.data("rho");
  const double* pw = w.data("p");
  const double* mw = w.data("m");
  const double* sigw = walls ? w.data("sigma") : sig;
  const double c2 = P.c0 * P.c0;

  // Per-source factors, once per particle rather than once per pair: V_j^2 = (1/sigma_j)^2 and
  // m_j/rho_j, for the fluid and the walls.
  const std::size_t nf = f.size(), nw = walls ? w.size() : 0;
  double* V2f = sys.work(0, nf).data();
  double* mrf = sys.work(1, nf).data();
  double* V2w = sys.work(2, nw).data();
  double* mrw = sys.work(3, nw).data();

  // One row at a time: every entry's terms in one vectorised loop, then the sums (LaneSums).
  // The pair terms are the functions of equations/*.hpp, called with three reciprocals a pair
  // (1/r in the kernel gradient, 1/(rho_i + rho_j), 1/(r^2 + eta2)) and per-particle factors
  // (1/m_i, V_j^2, m_j/rho_j) in place of the formulas' divisions; the inter-particle averaged
  // viscosity 2 mu_i mu_j/(mu_i + mu_j) is 2 nu rho_i rho_j/(rho_i + rho_j).
  // tests/unit/test_rates.py checks the rates against a direct NumPy evaluation of the formulas.
  // Each entry contributes one term per component to each sum, and the sums are formed in an
  // order fixed by the rows, so results do not depend on the thread count.
  constexpr int kA = 0, kB = D, kDp = 2 * D, kFields = 2 * D + 1;
  const double nu = P.nu, eta2 = P.eta2, pb = P.pb, nu_e = P.nu_edac;
  const bool edac = P.edac;
  const std::array<double, D> gvec = [&] {
    std::array<double, D> g{};
    for (int a = 0; a < D; ++a) g[a] = P.g[a];
    return g;
  }();
  const NeighborList& ff = sys.ff();
  const NeighborList& fw = sys.fw();

  // Rows by blocks of 64, shared out by affinity with stealing (AffineBlocks, parallel.hpp) rather
  // than split statically, which makes every call wait for the slower thread.
  constexpr std::size_t kRowBlock = 64;
  AffineBlocks rows(static_cast<std::int64_t>((nf + kRowBlock - 1) / kRowBlock));
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::int64_t jj = 0; jj < static_cast<std::int64_t>(nf); ++jj) {
      const auto j = static_cast<std::size_t>(jj);
      const double V = 1.0 / sig[j];
      V2f[j] = V * V;
      mrf[j] = m[j] / rho[j];
    }
#pragma omp for schedule(static)
    for (std::int64_t jj = 0; jj < static_cast<std::int64_t>(nw); ++jj) {
      const auto j = static_cast<std::size_t>(jj);
      const double V = 1.0 / sigw[j];
      V2w[j] = V * V;
      mrw[j] = mw[j] / rhow[j];
    }
    RowScratch& rs = thread_row_scratch();
    rows.run([&](std::int64_t blk) {
      const std::size_t i0 = static_cast<std::size_t>(blk) * kRowBlock, i1 = std::min(nf, i0 + kRowBlock);
      for (std::size_t i = i0; i < i1; ++i) {
        const Vec<D> xi = load<D>(xf, i);
        const double ui0 = uf[0][i], ui1 = uf[1][i], ui2 = uf[D - 1][i];
        const double rhoi = rho[i], pi = p[i], Vi = 1.0 / sig[i];
        const auto nbr = fluid_wall_rows<kFields>(rs, ff, fw, walls, i);
        const PaddedRow &rf = nbr.fluid, &rw = nbr.wall;
        double* const* F = nbr.F();
        // The neighbour average of p (Ramachandran & Puri's p_avg) over this row, here rather than in
        // a pass of its own: the row's indices and p_j are then read from cache for the terms below
        // (F[kDp] serves as its buffer until the terms overwrite it).
        const double pa = pavg ? (pavg[i] = average_pressure_of(rf, rw, p, pw, F[kDp])) : 0.0;
        const double inv_mi = 1.0 / m[i];
        // A_i = rho_i u_i (x) (uhat_i - u_i), as scalars (a matrix read in the loop stops GCC
        // from vectorising it).
        const double rui0 = rhoi * ui0, rui1 = rhoi * ui1, rui2 = rhoi * ui2;
        const double wi0 = uh[0][i] - ui0, wi1 = uh[1][i] - ui1, wi2 = uh[D - 1][i] - ui2;
        const double A00 = rui0 * wi0, A01 = rui0 * wi1, A10 = rui1 * wi0, A11 = rui1 * wi1;
        const double A02 = rui0 * wi2, A12 = rui1 * wi2, A20 = rui2 * wi0, A21 = rui2 * wi1, A22 = rui2 * wi2;
        (void)A20, (void)A21, (void)A22;
        const double Vi2 = Vi * Vi, pia = pi - pa;
        const double kvisc = 2.0 * nu * rhoi, kdiff = 2.0 * nu_e * rhoi, kdiv = rhoi * c2;

        // Terms shared by fluid and wall sources into fields A (momentum), B (transport velocity)
        // and Dp (pressure rate); uj enters the divergence, uv the viscous term. Returns X/m_i.
        auto common = [&](std::size_t t, double* const* F, double g0, double g1, double g2, double r2, double Fr,
                          double mrj, double rhoj, double V2j, double pj, double uj0, double uj1, double uj2,
                          double uv0, double uv1, double uv2) EDACSPH_INLINE {
          const double Xm = eq::ipa_volume_factor(Vi2, V2j, inv_mi);
          const double irs = 1.0 / (rhoi + rhoj);
          const double ir2 = 1.0 / (r2 + eta2);
          const double sp = eq::ipa_pressure(Xm, pia, rhoi, pj - pa, rhoj, irs);  // both shifted by p_avg,i
          const double Fij = Fr * r2;
          const double rr = rhoj * irs;  // rho_j/(rho_i + rho_j)
          const double sv = eq::ipa_viscosity(Xm, eq::ipa_coefficient(kvisc, rr), Fij, ir2);
          const double bg = eq::background_pressure(pb, Xm);
          F[kA][t] = sp * g0 + sv * (ui0 - uv0);
          F[kA + 1][t] = sp * g1 + sv * (ui1 - uv1);
          F[kB][t] = bg * g0;
          F[kB + 1][t] = bg * g1;
          if constexpr (D == 3) {
            F[kA + 2][t] = sp * g2 + sv * (ui2 - uv2);
            F[kB + 2][t] = bg * g2;
          }
          const double udg = (ui0 - uj0) * g0 + (ui1 - uj1) * g1 + (D == 3 ? (ui2 - uj2) * g2 : 0.0);
          const double div = eq::edac_divergence(kdiv, mrj, udg);
          const double diff = eq::edac_diffusion_ipa(Xm, eq::ipa_coefficient(kdiff, rr), pi - pj, Fij, ir2);
          F[kDp][t] = div + diff;
          (void)g2, (void)uj2, (void)uv2;
          return Xm;
        };

        LaneSums<kFields> sums;

        // Fluid sources, with the artificial stress (V_i^2 + V_j^2)/m_i * 0.5 * (A_i + A_j) grad W,
        // A_j = rho_j u_j (x) (uhat_j - u_j).
        row_simd(
            box, rf, xi, xf,
            [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
              const double Fr = kern.F(r);
              const double g0 = Fr * x0, g1 = Fr * x1, g2 = Fr * x2;
              const double rhoj = rho[j];
              const double uj0 = uf[0][j], uj1 = uf[1][j], uj2 = uf[D - 1][j];
              const double Xm =
                  common(t, F, g0, g1, g2, r2, Fr, mrf[j], rhoj, V2f[j], p[j], uj0, uj1, uj2, uj0, uj1, uj2);
              const double ru0 = rhoj * uj0, ru1 = rhoj * uj1, ru2 = rhoj * uj2;
              const double w0 = uh[0][j] - uj0, w1 = uh[1][j] - uj1, w2 = uh[D - 1][j] - uj2;
              F[kA][t] += eq::artificial_stress_term<D>(Xm, A00 + ru0 * w0, A01 + ru0 * w1, A02 + ru0 * w2, g0, g1, g2);
              F[kA + 1][t] +=
                  eq::artificial_stress_term<D>(Xm, A10 + ru1 * w0, A11 + ru1 * w1, A12 + ru1 * w2, g0, g1, g2);
              if constexpr (D == 3)
                F[kA + 2][t] +=
                    eq::artificial_stress_term<D>(Xm, A20 + ru2 * w0, A21 + ru2 * w1, A22 + ru2 * w2, g0, g1, g2);
              (void)ru2, (void)w2;
            });
        // No self term in any rate (its terms are zero already, F(0) = 0, and left out of the sums).
        sums.add(F, rf, static_cast<std::int64_t>(i));

        if (walls) {
          row_simd(box, rw, xi, xw,
                   [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r)
                       EDACSPH_INLINE {
                         const double Fr = kern.F(r);
                         common(t, F, Fr * x0, Fr * x1, Fr * x2, r2, Fr, mrw[j], rhow[j], V2w[j], pw[j], uw[0][j],
                                uw[1][j], uw[D - 1][j], ugw[0][j], ugw[1][j], ugw[D - 1][j]);
                       });
          sums.add(F, rw);
        }
        for (int a = 0; a < D; ++a) {
          au[a][i] = sums.total(kA + a) + gvec[a];
          ah[a][i] = sums.total(kB + a);
        }
        if (edac) ap[i] = sums.total(kDp);
      }
    });
  }
}

}  // namespace edacsph
