// Momentum with transport velocity, shared by EDAC-TV (Ramachandran & Puri 2019, section 3.2) and
// TVF (Adami, Hu & Adams 2013), as a list of pair terms (sph/rate_driver.hpp): the number-density
// pressure gradient with inter-particle averaged pressure (IpaPressure; EDAC-TV:
// IpaPressureShifted, minus the local average pressure), the ArtificialStress, IpaViscosity and
// the BackgroundPressure acceleration of the transport velocity; and, for EDAC-TV, the pressure
// rate (EdacDivergence, EdacDiffusionIpa) and, as an option, the corrected-TVF terms
// (TvPressureAdvection, TvDivergenceCorrection; Adepu & Ramachandran 2021). Compile-time options:
// the average-pressure shift, the pressure rate and the corrected-TVF terms; pb = 0 or nu = 0 make
// zero terms.
#pragma once

#include "../equations/edac.hpp"
#include "../equations/momentum.hpp"
#include "../equations/transport_velocity.hpp"
#include "../equations/viscosity.hpp"
#include "../sph/rate_driver.hpp"
#include "params.hpp"

namespace edacsph {

struct TvParams {
  double c0 = 10.0, nu = 0.0, nu_edac = 0.0, pb = 0.0;
  std::optional<double> eta2;     // unset: 0.01 h^2
  bool subtract_average = false;  // EDAC-TV: p - p_avg in the pressure gradient (p_avg found and kept in pavg)
  bool edac = false;              // also compute the EDAC pressure rate ap
  bool ctvf = false;              // EDAC-TV: the corrected-TVF terms (TvPressureAdvection, TvDivergenceCorrection)
  std::vector<double> g;

  void validate() const {
    check_finite("TvParams", "c0", c0, true);
    check_finite("TvParams", "nu", nu);
    check_finite("TvParams", "nu_edac", nu_edac);
    check_finite("TvParams", "pb", pb);
    check_common("TvParams", eta2, g);
    if (ctvf && !edac) throw InputError("TvParams: ctvf needs edac (its pressure term adds to the EDAC pressure rate)");
  }
};

// p_avg (average_pressure_of, equations/momentum.hpp) of every fluid particle, into pavg.
template <int D>
void average_pressure(System<D>& sys) {
  auto& f = sys.fluid();
  const double* p = f.data("p");
  double* pavg = f.data("pavg");
  const bool walls = sys.has_wall();
  const double* pw = walls ? sys.wall().data("p") : p;
  const NeighborList &ff = sys.ff(), &fw = sys.fw();
  for_each_particle_rows(f.size(), [&](std::size_t i, RowScratch& rs) {
    const auto nbr = fluid_wall_rows<1>(rs, ff, fw, walls, i);
    pavg[i] = average_pressure_of(nbr.fluid, nbr.wall, p, pw, nbr.fields[0]);
  });
}

template <int D, class K>
void tv_rates(System<D>& sys, const K& kern, const TvParams& P) {
  P.validate();
  const RateSetup<D> setup{eta2_or_default(P.eta2, sys.h()), body_force<D>("TvParams", P.g)};
  const auto rest = std::make_tuple(ArtificialStress{}, IpaViscosity{P.nu}, BackgroundPressure{P.pb});
  with_flags(
      [&](auto shift, auto edac) {
        constexpr bool kShift = decltype(shift)::value, kEdac = decltype(edac)::value;
        IpaPressureTerm<kShift> pressure;
        if constexpr (kShift) pressure.pavg = sys.fluid().data("pavg");
        // the corrected-TVF terms go last: without them every other coefficient rounds as before
        auto run = [&](auto ctvf) {
          constexpr bool kCtvf = decltype(ctvf)::value;
          run_terms(sys, kern, setup,
                    std::tuple_cat(std::make_tuple(pressure), rest,
                                   term_if<kEdac>(EdacDivergence{P.c0}, EdacDiffusionIpa{P.nu_edac}),
                                   term_if<kCtvf>(TvPressureAdvection{}, TvDivergenceCorrection{})));
        };
        if constexpr (kEdac)
          with_flags(run, P.ctvf);
        else
          run(std::false_type{});
      },
      P.subtract_average, P.edac);
}

}  // namespace edacsph
