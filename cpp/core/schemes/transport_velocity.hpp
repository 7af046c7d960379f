// Momentum with transport velocity, shared by EDAC-TV (Ramachandran & Puri 2019, section 3.2) and
// TVF (Adami, Hu & Adams 2013): number-density pressure gradient with inter-particle averaged
// pressure (optionally minus the local average pressure), artificial stress, inter-particle
// averaged viscosity, background-pressure acceleration of the transport velocity; and, for EDAC,
// the pressure rate. One fused gather over fluid and wall neighbours.
#pragma once

#include "../equations/edac.hpp"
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
  bool subtract_average = false;  // EDAC-TV: p - p_avg in the pressure gradient
  bool edac = false;              // also compute the EDAC pressure rate ap
  Vec<D> g = Vec<D>::Zero();
};

// p_avg_i = unweighted mean of p_j over every neighbour within the support, self and walls included.
template <int D>
void average_pressure(System<D>& sys) {
  auto& f = sys.fluid();
  const double* p = f.data("p");
  double* pavg = f.data("pavg");
  const bool walls = sys.has_wall();
  const double* pw = walls ? sys.wall().data("p") : p;
  const auto& ff = sys.ff();
  const auto& fw = sys.fw();
  for_each_particle(f.size(), [&](std::size_t i) {
    double s = 0.0;
    for (Offset k = ff.offsets[i]; k < ff.offsets[i + 1]; ++k) s += p[ff.indices[k]];
    Offset cnt = ff.offsets[i + 1] - ff.offsets[i];
    if (walls) {
      for (Offset k = fw.offsets[i]; k < fw.offsets[i + 1]; ++k) s += pw[fw.indices[k]];
      cnt += fw.offsets[i + 1] - fw.offsets[i];
    }
    pavg[i] = cnt > 0 ? s / static_cast<double>(cnt) : 0.0;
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
  const double* pavg = P.subtract_average ? f.data("pavg") : nullptr;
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

  // One row at a time: the terms of every entry in one vectorised loop (the arithmetic of the
  // equations/*.hpp functions, written out so that it vectorises, with the same operations in the
  // same order), then the sums in row order, each term added separately exactly as the per-pair
  // fold `acc += a; acc += b; ...` does. Results are bitwise those of that fold.
  constexpr int kT1 = 0, kT2 = D, kT3 = 2 * D, kB = 3 * D, kDp = 4 * D, kFields = 4 * D + 1;
  const double nu = P.nu, eta2 = P.eta2, pb = P.pb, nu_e = P.nu_edac;
  const bool edac = P.edac;
  for_each_particle_rows(f.size(), [&](std::size_t i, RowScratch& rs) {
    const Vec<D> xi = load<D>(xf, i), ui = load<D>(uf, i);
    const double mi = m[i], rhoi = rho[i], pi = p[i], Vi = 1.0 / sig[i];
    const double pa = pavg ? pavg[i] : 0.0;
    const Mat<D> Ai = eq::artificial_stress<D>(rhoi, ui, load<D>(uh, i));
    // Scalars, not the matrix: a matrix read inside the row loop keeps GCC from vectorising it.
    const double A00 = Ai(0, 0), A01 = Ai(0, 1), A10 = Ai(1, 0), A11 = Ai(1, 1);
    const double A02 = Ai(0, D - 1), A12 = Ai(1, D - 1), A20 = Ai(D - 1, 0), A21 = Ai(D - 1, 1), A22 = Ai(D - 1, D - 1);
    (void)A02, (void)A12, (void)A20, (void)A21, (void)A22;
    const double ui0 = ui[0], ui1 = ui[1], ui2 = ui[D - 1];
    const double Vi2 = Vi * Vi, mui = rhoi * nu, pia = pi - pa;
    std::array<double, D> acc{}, acch{};
    double dpdt = 0.0;

    // Terms shared by fluid and wall sources: pressure (t1), viscosity (t2), background pressure
    // (b), pressure rate (dp). uj enters the divergence, uv the viscous term.
    auto common = [&](std::size_t t, double* const* F, double g0, double g1, double g2, double r2, double Fr,
                      double mj, double rhoj, double Vj, double pj, double uj0, double uj1, double uj2, double uv0,
                      double uv1, double uv2) EDACSPH_INLINE {
      const double X = Vi2 + Vj * Vj;
      const double pij = (rhoj * pia + rhoi * (pj - pa)) / (rhoi + rhoj);
      const double sp = -X * pij / mi;
      const double Fij = Fr * r2;
      const double muj = rhoj * nu;
      const double etaij = 2.0 * mui * muj / (mui + muj);
      const double sv = X * etaij * Fij / (mi * (r2 + eta2));
      const double bg = -pb * X / mi;
      F[kT1][t] = sp * g0;
      F[kT1 + 1][t] = sp * g1;
      F[kT2][t] = sv * (ui0 - uv0);
      F[kT2 + 1][t] = sv * (ui1 - uv1);
      F[kB][t] = bg * g0;
      F[kB + 1][t] = bg * g1;
      if constexpr (D == 3) {
        F[kT1 + 2][t] = sp * g2;
        F[kT2 + 2][t] = sv * (ui2 - uv2);
        F[kB + 2][t] = bg * g2;
      }
      // Dot products pair as Eigen's: a0 b0 + a1 b1 in 2D, a0 b0 + (a1 b1 + a2 b2) in 3D.
      const double udg = D == 2 ? (ui0 - uj0) * g0 + (ui1 - uj1) * g1
                                : (ui0 - uj0) * g0 + ((ui1 - uj1) * g1 + (ui2 - uj2) * g2);
      const double div = rhoi / rhoj * c2 * mj * udg;
      const double etae = 2.0 * nu_e * rhoi * rhoj / (rhoi + rhoj);
      const double diff = X / mi * etae * (pi - pj) * Fij / (r2 + eta2);
      F[kDp][t] = div + diff;
      (void)g2;
      (void)uj2;
      (void)uv2;
    };

    // Fluid sources.
    const NeighborList& ff = sys.ff();
    std::size_t n = row_length(ff, i);
    rs.ensure(n, kFields);
    std::array<double*, kFields> F{};
    for (int k = 0; k < kFields; ++k) F[k] = rs.field(k);
    double* const* Fp = F.data();
    row_simd(box, ff, i, xi, xf, [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
      const double Fr = kern.F(r);
      const double g0 = Fr * x0, g1 = Fr * x1, g2 = Fr * x2;
      const double Vj = 1.0 / sig[j];
      const double rhoj = rho[j];
      const double uj0 = uf[0][j], uj1 = uf[1][j], uj2 = uf[D - 1][j];
      common(t, Fp, g0, g1, g2, r2, Fr, m[j], rhoj, Vj, p[j], uj0, uj1, uj2, uj0, uj1, uj2);
      // Artificial stress (fluid sources only): (V_i^2 + V_j^2)/m_i * 0.5 * (A_i + A_j) grad W,
      // A_j = rho_j u_j (x) (uhat_j - u_j). (Eigen folds the scalar into the matrix of that
      // product: the terms are (c M_ab) g_b, summed over b in order, as here.)
      const double c = (Vi2 + Vj * Vj) / mi * 0.5;
      const double ru0 = rhoj * uj0, ru1 = rhoj * uj1, ru2 = rhoj * uj2;
      const double w0 = uh[0][j] - uj0, w1 = uh[1][j] - uj1, w2 = uh[D - 1][j] - uj2;
      if constexpr (D == 2) {
        Fp[kT3][t] = c * (A00 + ru0 * w0) * g0 + c * (A01 + ru0 * w1) * g1;
        Fp[kT3 + 1][t] = c * (A10 + ru1 * w0) * g0 + c * (A11 + ru1 * w1) * g1;
      } else {
        Fp[kT3][t] = c * (A00 + ru0 * w0) * g0 + (c * (A01 + ru0 * w1) * g1 + c * (A02 + ru0 * w2) * g2);
        Fp[kT3 + 1][t] =
            c * (A10 + ru1 * w0) * g0 + (c * (A11 + ru1 * w1) * g1 + c * (A12 + ru1 * w2) * g2);
        Fp[kT3 + 2][t] =
            c * (A20 + ru2 * w0) * g0 + (c * (A21 + ru2 * w1) * g1 + c * (A22 + ru2 * w2) * g2);
      }
      (void)ru2;
      (void)w2;
    });
    // Sums in row order, skipping the particle itself (no self term in any rate).
    const std::size_t self = find_in_row(ff.indices.data() + ff.offsets[i], n, static_cast<PIndex>(i));
    auto add_fluid = [&](std::size_t t0, std::size_t t1) {
      for (std::size_t t = t0; t < t1; ++t) {
        for (int a = 0; a < D; ++a) {
          acc[a] += Fp[kT1 + a][t];
          acc[a] += Fp[kT2 + a][t];
          acch[a] += Fp[kB + a][t];
        }
        if (edac) dpdt += Fp[kDp][t];
        for (int a = 0; a < D; ++a) acc[a] += Fp[kT3 + a][t];
      }
    };
    add_fluid(0, std::min(self, n));
    if (self < n) add_fluid(self + 1, n);

    if (walls) {
      const NeighborList& fw = sys.fw();
      n = row_length(fw, i);
      rs.ensure(n, kFields);
      for (int k = 0; k < kFields; ++k) F[k] = rs.field(k);
      row_simd(box, fw, i, xi, xw, [&](std::size_t t, std::size_t j, double x0, double x1, double x2, double r2, double r) EDACSPH_INLINE {
        const double Fr = kern.F(r);
        common(t, Fp, Fr * x0, Fr * x1, Fr * x2, r2, Fr, mw[j], rhow[j], 1.0 / sigw[j], pw[j], uw[0][j], uw[1][j],
               uw[D - 1][j], ugw[0][j], ugw[1][j], ugw[D - 1][j]);
      });
      for (std::size_t t = 0; t < n; ++t) {
        for (int a = 0; a < D; ++a) {
          acc[a] += Fp[kT1 + a][t];
          acc[a] += Fp[kT2 + a][t];
          acch[a] += Fp[kB + a][t];
        }
        if (edac) dpdt += Fp[kDp][t];
      }
    }
    for (int a = 0; a < D; ++a) {
      au[a][i] = acc[a] + P.g[a];
      ah[a][i] = acch[a];
    }
    if (ap) ap[i] = dpdt;
  });
}

}  // namespace edacsph
