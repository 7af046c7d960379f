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

  for_each_particle(f.size(), [&](std::size_t i) {
    const Vec<D> xi = load<D>(xf, i), ui = load<D>(uf, i);
    const double mi = m[i], rhoi = rho[i], pi = p[i], Vi = 1.0 / sig[i];
    const double pa = pavg ? pavg[i] : 0.0;
    const Mat<D> Ai = eq::artificial_stress<D>(rhoi, ui, load<D>(uh, i));
    Vec<D> acc = Vec<D>::Zero(), acch = Vec<D>::Zero();
    double dpdt = 0.0;

    auto common = [&](const Pair<D>& q, double mj, double rhoj, double Vj, double pj, const Vec<D>& uj,
                      const Vec<D>& uvisc, const Vec<D>& gradW, double Fij) {
      acc += eq::ipa_pressure_shifted(mi, Vi, Vj, pi, rhoi, pj, rhoj, pa) * gradW;
      acc += eq::ipa_viscosity(mi, Vi, Vj, rhoi, rhoj, P.nu, Fij, q.r2, P.eta2) * (ui - uvisc);
      acch += eq::background_pressure(P.pb, mi, Vi, Vj) * gradW;
      if (P.edac)
        dpdt += eq::edac_divergence(c2, mj, rhoi, rhoj, (ui - uj).dot(gradW)) +
                eq::edac_diffusion_ipa(mi, Vi, Vj, rhoi, rhoj, P.nu_edac, pi - pj, Fij, q.r2, P.eta2);
    };

    for_each_pair(box, sys.ff(), i, xi, xf, [&](const Pair<D>& q) {
      const auto j = static_cast<std::size_t>(q.j);
      if (j == i) return;
      const double Fr = kern.F(q.r);
      const Vec<D> gradW = Fr * q.xij;
      const Vec<D> uj = load<D>(uf, j);
      const double Vj = 1.0 / sig[j];
      common(q, m[j], rho[j], Vj, p[j], uj, uj, gradW, Fr * q.r2);
      const Mat<D> Aj = eq::artificial_stress<D>(rho[j], uj, load<D>(uh, j));
      acc += eq::artificial_stress_term<D>(mi, Vi, Vj, Ai, Aj, gradW);  // fluid sources only
    });
    if (walls) {
      for_each_pair(box, sys.fw(), i, xi, xw, [&](const Pair<D>& q) {
        const auto j = static_cast<std::size_t>(q.j);
        const double Fr = kern.F(q.r);
        common(q, mw[j], rhow[j], 1.0 / sigw[j], pw[j], load<D>(uw, j), load<D>(ugw, j), Fr * q.xij, Fr * q.r2);
      });
    }
    store<D>(au, i, acc + P.g);
    store<D>(ah, i, acch);
    if (ap) ap[i] = dpdt;
  });
}

}  // namespace edacsph
