// onion._onion: the library inside Python, for the package's onion.run, onion.cooling_curve,
// onion.parcel and onion.similarity (python/onion/api.py turns the text they return into
// dicts and arrays). The GIL is released while they compute; bad input raises
// onion.InputError (a ValueError) and a failed run onion.NumericalError (a RuntimeError),
// with the one-line message the command line prints.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "onion/analysis/similarity.hpp"
#include "onion/core/build_info.hpp"
#include "onion/core/error.hpp"
#include "onion/io/json.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/commands.hpp"
#include "onion/sim/run_folder.hpp"
#include "onion/sim/simulation.hpp"

namespace py = pybind11;

namespace {

// A fresh run of `input` (empty: the defaults) with `sets` into `out`; summary.json's text.
std::string run(const std::string& input, const std::string& out,
                const std::vector<std::string>& sets, bool progress) {
  onion::Options opts =
      input.empty() ? onion::default_options(sets) : onion::load_options(input, sets);
  opts.output.progress = progress;
  const std::filesystem::path dir = out.empty() ? opts.output.dir : out;
  opts.output.dir = dir.string();
  onion::Simulation sim(std::move(opts));
  sim.check_makes_a_step();
  onion::run_in_folder(sim, dir);
  std::ostringstream summary;
  summary << std::ifstream(dir / "summary.json").rdbuf();
  return summary.str();
}

std::string similarity(double gamma) {
  onion::analysis::SimilarityOptions options;
  options.gamma = gamma;
  std::ostringstream profile;
  onion::analysis::write_similarity_profile(profile, onion::analysis::SimilaritySolution(options));
  return profile.str();
}

}  // namespace

PYBIND11_MODULE(_onion, m) {
  m.doc() = "onion's library (the package onion wraps it)";
  py::register_exception<onion::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<onion::NumericalError>(m, "NumericalError", PyExc_RuntimeError);
  m.attr("version") = onion::build_info().version;
  m.attr("git_commit") = onion::build_info().git_commit;
  const auto released = py::call_guard<py::gil_scoped_release>();
  m.def("run", &run, py::arg("input"), py::arg("out"), py::arg("sets"), py::arg("progress"),
        released);
  m.def(
      "cooling_curve",
      [](const std::string& input, const std::vector<std::string>& sets, double n_H, double z,
         double T_min, double T_max, double points_per_dex) {
        onion::cooling::CoolingCurveRequest request;
        request.n_H = n_H;
        request.z = z;
        request.t_min = T_min;
        request.t_max = T_max;
        request.points_per_dex = points_per_dex;
        return onion::cooling_curve_csv(input, sets, request);
      },
      released);
  m.def(
      "parcel",
      [](const std::string& input, const std::vector<std::string>& sets, double n_H, double T_start,
         double T_end, double t_stop, const std::string& integrator, double dt, double rtol,
         double atol, const std::string& mode, double z) {
        onion::energy::ParcelRequest request;
        request.n_H = n_H;
        request.T0 = T_start;
        request.T_end = T_end;
        request.t_stop = t_stop;
        request.integrator.name = integrator;
        request.dt = dt;
        request.integrator.rtol = rtol;
        request.integrator.atol_rel = atol;
        const auto parsed = onion::energy::parcel_mode_names.find(mode);
        if (!parsed) throw onion::InputError("mode " + mode + ": must be isochoric or isobaric");
        request.mode = *parsed;
        request.z = z;
        return onion::parcel_csv(input, sets, request);
      },
      released);
  m.def("similarity", &similarity, py::arg("gamma"), released);
}
