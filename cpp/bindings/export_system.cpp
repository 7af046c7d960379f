// System2D / System3D: the particle system with its neighbour lists, the stages every scheme
// shares (number density, Adami walls) and the integrators. Each stage is one call that runs every
// particle loop in C++ with the GIL released; the schemes' own stages are bound in export_<scheme>.cpp.
#include <algorithm>

#include "common.hpp"
#include "core/sph/integrators.hpp"
#include "core/sph/open_boundary.hpp"

namespace edacsph::bind {
namespace {

template <int D>
Vec<D> to_vec(const std::vector<double>& v, const char* what) {
  if (v.size() != D) throw InputError(std::string(what) + ": expected " + std::to_string(D) + " components");
  Vec<D> out;
  for (int a = 0; a < D; ++a) out[a] = v[a];
  return out;
}

std::vector<ScalarVar> scalar_vars(const std::vector<std::array<std::string, 3>>& s) {
  std::vector<ScalarVar> out;
  for (const auto& t : s) out.push_back({t[0], t[1], t[2]});
  return out;
}

py::array nl_array(const std::vector<Offset>& v) {
  return py::array_t<Offset>(static_cast<py::ssize_t>(v.size()), v.data());
}
py::array nl_array(const std::vector<PIndex>& v) {
  return py::array_t<PIndex>(static_cast<py::ssize_t>(v.size()), v.data());
}

template <int D>
void export_system(py::module_& m, const char* name) {
  using S = System<D>;
  using PA = ParticleArray<D>;
  using release = py::call_guard<py::gil_scoped_release>;
  py::class_<S>(m, name)
      .def(py::init([](std::shared_ptr<PA> fluid, std::shared_ptr<PA> wall, const std::vector<double>& lo,
                       const std::vector<double>& hi, const std::vector<bool>& periodic, KernelKind kernel, double h) {
             return std::make_unique<S>(std::move(fluid), std::move(wall), make_box<D>(lo, hi, periodic), kernel, h);
           }),
           py::arg("fluid"), py::arg("wall").none(true), py::arg("lo"), py::arg("hi"), py::arg("periodic"),
           py::arg("kernel"), py::arg("h"), py::keep_alive<1, 2>(), py::keep_alive<1, 3>())
      .def_property_readonly("radius", &S::radius)
      .def("update_neighbors", &S::update_neighbors, py::arg("reorder") = false, py::arg("fluid_density") = false,
           release(),
           "Bring the neighbour lists up to date: rebuilt at every call without a skin (reorder: sort "
           "the fluid by cell first), with one only when a particle moved more than half the skin "
           "(then always sorted); fluid_density: when rebuilt, also sum the fluid-fluid number "
           "density, used by the next number_density call. Returns whether the lists were rebuilt.")
      .def("walls_changed", &S::walls_changed,
           "Wall particles moved or were replaced: the next update rebuilds every list.")
      .def("set_skin", &S::set_skin, py::arg("skin"),
           "Keep the lists over several steps with this skin (a length; 0: rebuilt every update); "
           "adds the fluid properties x_nl, y_nl[, z_nl] (the positions of the last build).")
      .def_property_readonly("skin", &S::skin)
      .def_property("narrow_lists", &S::narrow_lists, &S::set_narrow_lists,
                    "Whether the fluid-fluid list is held in the narrow form (16 bits an entry, relative to "
                    "a base per row: half the memory of the wide form), as it is without a skin wherever no "
                    "row spans more than 65,536 fluid indices (after a build that found one, the wide form is kept). "
                    "Set False to keep the wide form from the next build on, True to try the narrow one "
                    "again; the form changes the storage only, never a result.")
      .def_property_readonly("list_radius", &S::list_radius)
      .def_property_readonly("builds", &S::builds, "Number of list builds so far.")
      .def_property_readonly("list_refills", &S::list_refills,
                             "Passes of the list builds (fluid-fluid, fluid-wall, wall-fluid) beyond one "
                             "per build: a first build counts its rows first, a list with a row that "
                             "outgrew its slot passes again, and so does a fluid-fluid list whose rows "
                             "outgrew the narrow form (once: later builds keep the wide form).")
      .def("restore_lists", &S::restore_lists, release(),
           "Rebuild the lists with a skin from the positions of their last build (a restart).")
      .def("capture_wall_forces", &S::capture_wall_forces, py::arg("on"),
           "Keep the fluid-wall momentum contributions of the following rate evaluations, for "
           "reduce_wall_forces.")
      .def("reduce_wall_forces", &S::reduce_wall_forces, release(),
           "The wall columns fx, fy[, fz] and fpx, fpy[, fpz] (pressure part): the force the fluid "
           "exerts on each wall particle in the last evaluation that captured it; False when none did.")
      .def(
          "number_density",
          [](S& s, bool set_rho, bool wall_sigma) {
            with_kernel<D>(s.kernel(), s.h(), [&](const auto& k) { s.number_density(k, set_rho, wall_sigma); });
          },
          py::arg("set_rho"), py::arg("wall_sigma") = true, release(),
          "sigma = sum W for the fluid (rho = m sigma with set_rho) and, with wall_sigma, the walls.")
      .def(
          "wall_bc",
          [](S& s, const std::vector<double>& g, bool clamp, double d_floor) {
            const Vec<D> gv = to_vec<D>(g, "g");
            with_kernel<D>(s.kernel(), s.h(), [&](const auto& k) { s.wall_bc(k, gv, clamp, d_floor); });
          },
          py::arg("g"), py::arg("clamp_p"), py::arg("d_floor") = 0.0, release(),
          "Adami wall pressure p and ghost velocity ug, vg[, wg]; d_floor > 0: the linear ghost "
          "velocity from the offsets dwx, dwy[, dwz], the fluid's mean at least d_floor from the surface.")
      .def("wall_surface_offsets", &S::wall_surface_offsets, py::arg("half_dx"), release(),
           "The wall columns dwx, dwy[, dwz]: each wall particle less its foot on the surface, half_dx "
           "short of the nearest fluid particle (call on the start lattice; 0 where no fluid is near).")
      .def(
          "wall_normals", [](S& s) { with_kernel<D>(s.kernel(), s.h(), [&](const auto& k) { s.wall_normals(k); }); },
          release(),
          "Unit wall normals into the wall, nx, ny[, nz] (wall columns), from the walls' kernel-sum "
          "gradient; computed once per build of the wall lists.")
      .def(
          "round_rates",
          [](S& s, const std::vector<std::string>& names, int bits) {
            auto& f = s.fluid();
            if (bits < 2 || bits > 24)
              throw std::invalid_argument("round_rates: bits must be in [2, 24], got " + std::to_string(bits));
            for (const auto& n : names) {
              if (!f.has(n)) throw std::invalid_argument("round_rates: fluid has no property '" + n + "'");
            }
            std::vector<double*> cols;
            for (const auto& n : names) cols.push_back(f.data(n));
            // the loops share one region without barriers: each column once
            std::sort(cols.begin(), cols.end());
            cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
            const std::size_t n = f.size();
#pragma omp parallel  // one region for every column
            for (double* v : cols) simd_loop_nowait(n, [=](std::size_t i) { v[i] = round_to_float_bits(v[i], bits); });
          },
          py::arg("names"), py::arg("bits") = 24,
          "Round the named fluid properties, in place, to the nearest float32 value with `bits` "
          "significant bits (24: plain float32): the carried rates, so that a snapshot holds them "
          "exactly in single precision and its shuffled bytes compress well.")
      .def(
          "pec_tv_step",
          [](S& s, double dt, const std::vector<std::array<std::string, 3>>& sc, bool predict) {
            if (predict)
              pec_tv_step(s.fluid(), dt, scalar_vars(sc), true);
            else  // the wrap in the step's own region
              pec_tv_step(s.fluid(), dt, scalar_vars(sc), false, [&s] { s.wrap_fluid_in_region(); });
          },
          py::arg("dt"), py::arg("scalars"), py::arg("predict"), release())
      .def(
          "kdk_tv_step",
          [](S& s, double dt, bool first) {
            kdk_tv_step(s.fluid(), dt, first);
            if (first) s.wrap_fluid();
          },
          py::arg("dt"), py::arg("first"), release())
      .def(
          "pec_predict",
          [](S& s, double dt, const std::vector<std::array<std::string, 3>>& sc) {
            pec_predict(s.fluid(), dt, scalar_vars(sc));
          },
          py::arg("dt"), py::arg("scalars"), release())
      .def(
          "pec_correct",
          [](S& s, double dt, const std::vector<std::array<std::string, 3>>& sc) {
            pec_correct(s.fluid(), dt, scalar_vars(sc), [&s] { s.wrap_fluid_in_region(); });
          },
          py::arg("dt"), py::arg("scalars"), release())
      .def(
          "first_non_finite",
          [](const S& s, bool wall, const std::vector<std::string>& props) {
            if (wall && !s.has_wall()) return std::pair<std::string, std::int64_t>{"", -1};
            return first_non_finite(wall ? s.wall() : s.fluid(), props);
          },
          py::arg("wall"), py::arg("props"))
      .def(
          "first_beyond",
          [](const S& s, bool wall, const std::vector<std::string>& props, const std::vector<double>& bounds) {
            if (wall && !s.has_wall()) return std::tuple<std::string, std::int64_t, double>{"", -1, 0.0};
            return first_beyond(wall ? s.wall() : s.fluid(), props, bounds);
          },
          py::arg("wall"), py::arg("props"), py::arg("bounds"),
          "(property, index, value) of the first |value| beyond its bound (NaN included), or ('', -1, 0).")
      .def(
          "kinetic_energy", [](const S& s) { return kinetic_energy(s.fluid()); },
          "sum m |u|^2 / 2 over the fluid, the same bits for any thread count.")
      .def(
          "apply_open_boundaries",
          [](S& s, const OpenParams& P, double dt) {
            OpenExchange ex;
            {
              py::gil_scoped_release nogil;
              with_kernel<D>(s.kernel(), s.h(), [&](const auto& k) { ex = apply_open_boundaries(s, k, P, dt); });
            }
            return py::make_tuple(py::array_t<double>(static_cast<py::ssize_t>(ex.created.size()), ex.created.data()),
                                  py::array_t<double>(static_cast<py::ssize_t>(ex.removed.size()), ex.removed.data()));
          },
          py::arg("params"), py::arg("dt"),
          "Set inlet and outlet particles from the fluid, then move particles across the planes (creating "
          "and removing them: the lists are void until the next update_neighbors). Returns the masses "
          "created and removed.")
      .def(
          "remove_fluid",
          [](S& s, py::array_t<bool, py::array::c_style | py::array::forcecast> mask) {
            const std::size_t n = s.fluid().size();
            if (mask.ndim() != 1 || static_cast<std::size_t>(mask.shape(0)) != n)
              throw InputError("remove_fluid: the mask must hold one entry per fluid particle (" + std::to_string(n) +
                               ")");
            const bool* out = mask.data();
            std::vector<std::int64_t> rows;
            rows.reserve(n);
            for (std::size_t i = 0; i < n; ++i)
              if (!out[i]) rows.push_back(static_cast<std::int64_t>(i));
            if (rows.size() == n) return std::size_t{0};
            if (rows.empty()) throw InputError("remove_fluid: the mask removes every fluid particle");
            s.replace_fluid_rows(rows.data(), rows.size());
            return n - rows.size();
          },
          py::arg("mask"),
          "Remove the fluid particles where mask is True, the others keeping their order (the lists are "
          "void until the next update_neighbors). Returns the count removed.")
      .def(
          "zero_buffer_rates", [](S& s, const OpenParams& P) { zero_buffer_rates(s, P); }, py::arg("params"), release(),
          "Set the carried rates of inlet and outlet particles to zero (after each evaluation).")
      .def_property_readonly("fluid_changed", &S::fluid_changed,
                             "Particles were created or removed since the neighbour lists were built.")
      .def(
          "neighbor_lists",
          [](const S& s) {
            py::dict d;
            auto put = [&](const char* k, const NeighborList& nl) {
              const NeighborList w = nl.widened();
              d[k] = py::make_tuple(nl_array(w.offsets), nl_array(w.indices));
            };
            put("fluid-fluid", s.ff());
            put("fluid-wall", s.fw());
            put("wall-fluid", s.wf());
            put("wall-wall", s.wall_wall_list());
            return d;
          },
          "Copies of the CSR lists (offsets, indices), for inspection and tests.");
}

}  // namespace

void export_open_boundaries(py::module_& m) {
  py::class_<OpenZone>(m, "OpenZone", "One inlet or outlet (core side of edacsph.open_boundary).")
      .def(py::init<>())
      .def_readwrite("kind", &OpenZone::kind)
      .def_readwrite("axis", &OpenZone::axis)
      .def_readwrite("direction", &OpenZone::direction)
      .def_readwrite("face", &OpenZone::face)
      .def_readwrite("length", &OpenZone::length)
      .def_readwrite("profile", &OpenZone::profile)
      .def_readwrite("speed", &OpenZone::speed)
      .def_readwrite("lo", &OpenZone::lo)
      .def_readwrite("hi", &OpenZone::hi)
      .def_readwrite("treatment", &OpenZone::treatment);
  py::class_<OpenParams>(m, "OpenParams", "The open boundaries of a system.")
      .def(py::init<>())
      .def_readwrite("zones", &OpenParams::zones)
      .def_readwrite("rho0", &OpenParams::rho0)
      .def_readwrite("c0", &OpenParams::c0)
      .def_readwrite("tau", &OpenParams::tau)
      .def_readwrite("average", &OpenParams::average)
      .def_readwrite("zero_rates", &OpenParams::zero_rates)
      .def_readwrite("uhat", &OpenParams::uhat);
}

void export_system(py::module_& m) {
  export_open_boundaries(m);
  export_system<2>(m, "System2D");
  export_system<3>(m, "System3D");
}

}  // namespace edacsph::bind
