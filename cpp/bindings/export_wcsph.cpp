// Weakly compressible SPH: WcsphParams, the rate stage wcsph_rates(system, params), the XSPH
// advection, and the Tait equation of state on NumPy arrays.
#include "common.hpp"
#include "core/schemes/wcsph.hpp"

namespace edacsph::bind {
namespace {

enum class TaitFn { Pressure, Density, SoundSpeed };

py::array_t<double> tait(TaitFn fn, const ArrayD& in, double rho0, double c0, double gamma) {
  const eq::Tait t(rho0, c0, gamma);
  auto out = py::array_t<double>(in.request().shape);
  const double* a = in.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < in.size(); ++i) {
    switch (fn) {
      case TaitFn::Pressure: o[i] = t.pressure(a[i]); break;
      case TaitFn::Density: o[i] = t.density(a[i]); break;
      case TaitFn::SoundSpeed: o[i] = t.sound_speed(a[i]); break;
    }
  }
  return out;
}

}  // namespace

void export_wcsph(py::module_& m) {
  using P = WcsphParams;
  ParamsClass<P>(m, "WcsphParams", "Parameters of the WCSPH rates (cpp/core/schemes/wcsph.hpp).")
      .field("rho0", &P::rho0, "reference density of the Tait law")
      .field("c0", &P::c0, "reference sound speed of the Tait law")
      .field("gamma", &P::gamma, "Tait exponent (>= 1)")
      .field("eta2", &P::eta2, "regulariser of 1/(r^2 + eta2); None: 0.01 h^2")
      .field("alpha", &P::alpha, "Monaghan artificial viscosity alpha")
      .field("beta", &P::beta, "Monaghan artificial viscosity beta")
      .field("nu", &P::nu, "Morris laminar kinematic viscosity (0: off)")
      .field("tensile", &P::tensile, "Monaghan's tensile correction (needs dx)")
      .field("dx", &P::dx, "initial particle spacing, for f = W/W(dx)")
      .field("delta", &P::delta, "Molteni-Colagrossi density diffusion (0: off)")
      .field("xsph", &P::xsph, "XSPH epsilon (0: off)")
      .field("clamp_wall_pressure", &P::clamp_wall_pressure, "keep the Adami wall pressure >= 0")
      .field("g", &P::g, "body force, one component per dimension (empty: none)");
  def_rate_stage<P>(
      m, "wcsph_rates", [](auto& s, const auto& k, const P& p) { wcsph_rates(s, k, p); },
      "Tait pressure, Adami walls (p_w, rho_w = Tait^-1(p_w)), then arho, au.. and the XSPH correction.");
  def_stage(
      m, "xsph_advect", [](System<2>& s, double step) { xsph_advect(s, step); },
      [](System<3>& s, double step) { xsph_advect(s, step); }, "x += step * (u_xsph, v_xsph[, w_xsph]), then wrap.",
      py::arg("step"));
  auto def_tait = [&](const char* name, TaitFn fn, const char* in, const char* doc) {
    m.def(
        name, [fn](const ArrayD& a, double rho0, double c0, double gamma) { return tait(fn, a, rho0, c0, gamma); },
        py::arg(in).noconvert(), py::arg("rho0"), py::arg("c0"), py::arg("gamma"), doc);
  };
  def_tait("tait_pressure", TaitFn::Pressure, "rho", "p = B[(rho/rho0)^gamma - 1], B = rho0 c0^2/gamma.");
  def_tait("tait_density", TaitFn::Density, "p", "rho = rho0 (1 + p/B)^(1/gamma) (the inverse law).");
  def_tait("tait_sound_speed", TaitFn::SoundSpeed, "rho", "c = c0 (rho/rho0)^((gamma-1)/2).");
}

}  // namespace edacsph::bind
