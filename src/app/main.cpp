// The onion command-line program: parses the command line and hands over to the library.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "onion/analysis/similarity.hpp"
#include "onion/analysis/white_frenk.hpp"
#include "onion/cooling/cooling_curve.hpp"
#include "onion/core/build_info.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/energy/parcel.hpp"
#include "onion/io/checkpoint.hpp"
#include "onion/io/folder_lock.hpp"
#include "onion/io/json.hpp"
#include "onion/io/text_file.hpp"
#include "onion/problems/polytrope.hpp"
#include "onion/setup/config.hpp"
#include "onion/sim/commands.hpp"
#include "onion/sim/run_folder.hpp"
#include "onion/sim/simulation.hpp"
#include "onion/sim/stop_request.hpp"
#include "onion/sim/wall_limit.hpp"
#include "onion/sweep/sweep.hpp"
#if ONION_MPI
#include "sweep/mpi_sweep.hpp"
#endif

namespace {

// Exit codes: 0 success, 1 numerical failure of a run, 2 bad input or command line, 3 a run
// stopped before its --wall-limit, 128 + N a run ended early by signal N (report).
constexpr int exit_numerical = 1;
constexpr int exit_input = 2;
constexpr int exit_wall_limit = 3;

// What `onion run` was asked besides the input: where, how quietly, until when.
struct RunRequest {
  std::string out;
  std::vector<std::string> sets;
  bool quiet = false;
  bool check = false;
  onion::sim::WallLimit wall_limit;
};

// The run's last line; its exit code: 0, 3 if it stopped at its wall-clock limit (a job
// script then knows to submit the next part), or 128 + the signal that interrupted it (as a
// shell reports a process killed by that signal, which the run would otherwise have been).
int report(const onion::RunSummary& s, const std::filesystem::path& dir, bool quiet) {
  if (s.status == "interrupted") {
    fmt::print(stderr, "onion: {}; outputs in {} (onion run --restart {} continues)\n", s.note,
               dir.string(), dir.string());
    const int signal = onion::sim::stop_signal();
    return signal != 0 ? 128 + signal : exit_wall_limit;
  }
  if (!quiet)
    fmt::print(stderr,
               "onion: {} steps to t = {:.6g} in {:.2f} s{}; energy error {:.3g}; outputs in {}\n",
               s.steps, s.t, s.wall_seconds, s.note.empty() ? "" : " (" + s.note + ")",
               s.energy_error, dir.string());
  return 0;
}

// A stop signal ends the run after a step once it is stepping; before (the set-up, such as a
// polytrope's relaxation, may take minutes) it ends the process at once, as nothing is
// written yet.
int run_and_report(onion::Simulation& sim, const std::filesystem::path& dir,
                   const RunRequest& request, bool fresh) {
  onion::sim::catch_stop_signals();
  sim.set_wall_limit(request.wall_limit);
  return report(fresh ? onion::run_in_folder(sim, dir) : sim.run(dir), dir, request.quiet);
}

// The number of processes an MPI launcher (mpirun, mpiexec: Open MPI, MPICH and the launchers
// that speak PMI) started together with this one, and this one's rank; 1 and 0 outside one.
struct MpiPlace {
  long size = 1, rank = 0;
};
MpiPlace mpi_place() {
  const auto number = [](const char* name) -> long {
    const char* text = std::getenv(name);
    return text != nullptr ? std::strtol(text, nullptr, 10) : -1;
  };
  for (const auto& [size, rank] : {std::pair{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"},
                                   std::pair{"PMI_SIZE", "PMI_RANK"}})
    if (number(size) > 0) return {number(size), std::max(0L, number(rank))};
  return {};
}

// A rank other than 0 refusing what every rank was asked: it exits silently, rank 0 saying why,
// but not at once: mpirun ends the whole job when the first rank exits with an error, which
// could be before rank 0 has said anything.
[[noreturn]] void leave_it_to_rank_0() {
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::exit(exit_input);
}

// `onion run`, and `onion sweep` without --mpi, are one process: N copies under mpirun would
// all write into one folder (and one died on HDF5's lock). Rank 0 says so, `what` (the command)
// and `instead` completing the line.
void refuse_under_mpi(const std::string& what, const std::string& instead) {
  const MpiPlace place = mpi_place();
  if (place.size <= 1) return;
  if (place.rank != 0) leave_it_to_rank_0();
  throw onion::InputError(fmt::format(
      "{} is one process, and an MPI launcher started {} of it: they would all write into one "
      "folder; {}",
      what, place.size, instead));
}

// With --check: the input checked as far as a run would check it before its first step (the
// keys, then the initial state, which is built: a polytrope's relaxation included), and the
// options printed resolved, every key with its value, as /config records them; nothing is
// written.
int run_command(const std::string& input, const RunRequest& request) {
  onion::Options opts = onion::load_options(input, request.sets);
  if (request.quiet) opts.output.progress = false;
  const std::filesystem::path dir = request.out.empty() ? opts.output.dir : request.out;
  opts.output.dir = dir.string();  // /config records where the run went
  const std::string resolved = request.check ? onion::to_toml(opts) : std::string();
  onion::Simulation sim(std::move(opts));
  sim.check_makes_a_step();  // before anything is written
  if (request.check) {
    std::cout << resolved;
    return 0;
  }
  return run_and_report(sim, dir, request, true);
}

// Continues the run in `dir` from its checkpoint. The options are the checkpoint's, or those
// of `input` and `sets` if given, which may differ from them only in keys that do not change
// physics (setup/config.hpp changes_physics).
int restart_command(const std::filesystem::path& dir, const std::string& input,
                    const RunRequest& request) {
  const std::vector<std::string>& sets = request.sets;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw onion::InputError(fmt::format("cannot restart {}: no such folder", dir.string()));
  const onion::FolderLock lock = onion::run_lock(dir);
  const onion::Checkpoint cp = onion::read_checkpoint(dir / "checkpoint.h5");
  // The resolved input of the checkpoint, where the user can read it.
  const std::filesystem::path saved_file = dir / "checkpoint.toml";
  onion::write_text_atomic(saved_file, cp.config_toml);
  const onion::Options saved = onion::load_options(saved_file);
  onion::Options opts =
      onion::load_options(input.empty() ? saved_file : std::filesystem::path(input), sets);
  const std::vector<std::string> differences = onion::physics_differences(saved, opts);
  if (!differences.empty())
    throw onion::InputError(fmt::format(
        "cannot restart {}: {}{}; a restart may change only run.t_end, run.max_steps, run.name "
        "and [output] keys",
        dir.string(), differences.front(),
        differences.size() > 1 ? fmt::format(" and {} more", differences.size() - 1) : ""));
  if (request.quiet) opts.output.progress = false;
  opts.output.dir = dir.string();
  const double t_end = opts.run.t_end;
  onion::Simulation sim(std::move(opts), cp);
  // A run already past its end would stop at once and say nothing (issue 22).
  if (!(sim.state().t < t_end))
    throw onion::InputError(
        fmt::format("cannot restart {}: run.t_end = {} is not after the checkpoint's t = {}",
                    dir.string(), t_end, sim.state().t));
  if (request.check) {
    std::cout << onion::to_toml(sim.options());
    return 0;
  }
  return run_and_report(sim, dir, request, false);
}

// `onion run`'s command line.
struct RunArguments {
  std::string input, restart, out, wall_limit;
  std::vector<std::string> sets;
  bool quiet = false, check = false;
};

void add_run_options(CLI::App& run, RunArguments& args) {
  run.add_option("input", args.input, "input file (TOML); optional with --restart");
  run.add_option("--restart", args.restart,
                 "continue the run in this output folder from its checkpoint.h5");
  run.add_option("--out", args.out, "output directory (default: [output] dir)");
  run.add_option("--set", args.sets, "override a key: --set section.key=value (repeatable)")
      ->allow_extra_args(false);
  run.add_flag("--quiet", args.quiet, "no progress line");
  run.add_flag("--check", args.check,
               "check the input (building the initial state) and print it resolved, every key "
               "with its value, as TOML; run nothing, write nothing");
  run.add_option("--wall-limit", args.wall_limit,
                 "stop with a checkpoint (exit code 3) before this much wall time from the "
                 "start, as sbatch --time writes it (HH:MM:SS, D-HH:MM, minutes, ...)");
}

// `onion run` once its command line is parsed; `started`: when the program (the job) started.
int run_subcommand(const RunArguments& args, onion::sim::WallLimit::Clock::time_point started) {
  RunRequest request{args.out, args.sets, args.quiet, args.check, {}};
  if (!args.wall_limit.empty())
    request.wall_limit = onion::sim::WallLimit(
        onion::sim::parse_wall_limit(args.wall_limit, "--wall-limit"), started, args.wall_limit);
  if (!args.restart.empty()) {
    if (!args.out.empty())
      throw onion::InputError("--restart continues in its own folder: drop --out");
    return restart_command(args.restart, args.input, request);
  }
  if (args.input.empty())
    throw onion::InputError("run: an input file (or --restart DIR) is required");
  return run_command(args.input, request);
}

// A command's errors as its one line on stderr and its exit code.
template <class Command>
int exit_code_of(Command&& command) {
  try {
    return command();
  } catch (const onion::InputError& e) {
    fmt::print(stderr, "onion: error: {}\n", e.what());
    return exit_input;
  } catch (const onion::NumericalError& e) {
    fmt::print(stderr, "onion: run failed: {}\n", e.what());
    return exit_numerical;
  } catch (const std::exception& e) {
    fmt::print(stderr, "onion: error: {}\n", e.what());
    return exit_numerical;
  }
}

// A command line CLI11 refused, in one line, as every other input error (its own report takes
// two).
int parse_error_exit(const CLI::ParseError& e) {
  std::string what = e.what();
  std::replace(what.begin(), what.end(), '\n', ' ');
  fmt::print(stderr, "onion: error: {} (onion --help lists the commands)\n", what);
  return exit_input;
}

#if ONION_MPI
// A sweep's task (argv as the local sweep would start `onion run` with, argv[0] included) run in
// this process by an MPI worker of `onion sweep --mpi`: parsed and run as `onion run` parses
// and runs it, with its messages and its exit code.
int run_in_process(const std::vector<std::string>& argv) {
  const auto started = onion::sim::WallLimit::Clock::now();
  CLI::App app;
  RunArguments args;
  add_run_options(*app.add_subcommand("run"), args);
  // CLI11 takes a vector without argv[0], last argument first.
  std::vector<std::string> reversed(argv.rbegin(), std::prev(argv.rend()));
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return parse_error_exit(e);
  }
  return exit_code_of([&] { return run_subcommand(args, started); });
}
#endif

// `onion sweep --mpi`.
int mpi_sweep([[maybe_unused]] const onion::sweep::SweepCommand& command) {
#if ONION_MPI
  return onion::sweep::run_sweep_mpi(command, run_in_process,
                                     [](const auto& sweep) { return exit_code_of(sweep); });
#else
  throw onion::InputError(
      "--mpi: this onion was built without MPI (install libopenmpi-dev and openmpi-bin, "
      "tools/install-deps does, and configure again)");
#endif
}

// The radial modes of the relaxed polytrope of an input file, as JSON on stdout.
int modes_command(const std::string& input, const std::vector<std::string>& sets, long count) {
  const onion::Options opts = onion::load_options(input, sets);
  const auto modes = onion::problems::polytrope_modes(opts, static_cast<std::size_t>(count));
  std::vector<double> omega, period;
  for (const auto& m : modes) {
    omega.push_back(m.omega);
    period.push_back(2.0 * onion::pi / m.omega);
  }
  nlohmann::ordered_json out;
  out["n_shells"] = opts.initial.n_shells;
  out["omega"] = omega;
  out["period"] = period;
  fmt::print("{}\n", onion::json_text(out));
  return 0;
}

// `text`, written whole (computed first, so that a failure leaves no half-written file) to
// `file` as the command-line `option` names it, or to stdout when `file` is empty; a file that
// cannot be written is bad input (exit code 2).
void write_output(const std::string& option, const std::string& file, const std::string& text) {
  if (file.empty()) {
    std::cout << text;
    return;
  }
  try {
    onion::write_text_atomic(file, text);
  } catch (const std::runtime_error& e) {
    throw onion::InputError(fmt::format("{} {}: {}", option, file, e.what()));
  }
}

// The cooling curve of the [cooling] keys of an input file (or the defaults), as CSV.
int cooling_curve_command(const std::string& input, const std::vector<std::string>& sets,
                          const std::string& uvb_file, const std::string& out,
                          onion::cooling::CoolingCurveRequest request) {
  std::vector<std::string> overrides = sets;
  if (!uvb_file.empty()) {
    overrides.push_back("cooling.uvb=table");
    overrides.push_back("cooling.uvb_file=" + uvb_file);
  }
  write_output("--out", out, onion::cooling_curve_csv(input, overrides, request));
  return 0;
}

// One gas parcel cooled through an energy integrator, with the [cooling], [gas], [scheme] and
// [units] keys of an input file (or the defaults), as CSV.
int parcel_command(const std::string& input, const std::vector<std::string>& sets,
                   const std::string& out, const std::string& mode,
                   onion::energy::ParcelRequest request) {
  const auto parsed = onion::energy::parcel_mode_names.find(mode);
  if (!parsed)
    throw onion::InputError(fmt::format("--mode {}: must be isochoric or isobaric", mode));
  request.mode = *parsed;
  write_output("--out", out, onion::parcel_csv(input, sets, request));
  return 0;
}

// Bertschinger's self-similar infall (TW95 §3.2): the profile as CSV on stdout or in `out`,
// and one shell's trajectory in `trajectory` if given.
int similarity_command(double gamma, const std::string& out, const std::string& trajectory) {
  onion::analysis::SimilarityOptions options;
  options.gamma = gamma;
  const onion::analysis::SimilaritySolution solution(options);
  std::ostringstream profile;
  onion::analysis::write_similarity_profile(profile, solution);
  fmt::print(stderr, "onion: similarity: gamma = {}, lambda_s = {:.15g}\n", gamma,
             solution.shock_radius());
  if (!trajectory.empty()) {
    std::ostringstream shell;
    onion::analysis::write_shell_trajectory(shell, solution);
    write_output("--trajectory", trajectory, shell.str());
  }
  write_output("--out", out, profile.str());
  return 0;
}

// The halos of `onion white-frenk`. Masses from 1 to 1e20 M_sun span every halo there is
// (the richest clusters have 1e15); at 1e300 the virial radius overflows. At most 1e5 rows:
// a step of 1e-12 dex would ask for 1e13. No halo forms before recombination (z ~ 1100).
void check_white_frenk_range(const onion::analysis::WhiteFrenkHalo& halo, double from, double to,
                             double step) {
  constexpr double max_log10_mass = 20.0, max_rows = 1e5, max_z = 1000.0;
  auto refuse = [](const std::string& what) { throw onion::InputError("white-frenk: " + what); };
  if (!(from >= 0.0 && to <= max_log10_mass && to >= from))
    refuse(
        fmt::format("--from {} --to {}: need 0 <= --from <= --to <= {}", from, to, max_log10_mass));
  if (!(step > 0.0) || !((to - from) / step < max_rows))
    refuse(
        fmt::format("--step {}: must be > 0 and give at most {} masses from --from {} to --to {}",
                    step, max_rows, from, to));
  if (!(halo.z > -1.0 && halo.z <= max_z))
    refuse(fmt::format("--z {}: must be in (-1, {}]", halo.z, max_z));
  if (!(halo.gas_fraction > 0.0 && halo.gas_fraction <= 1.0))
    refuse(fmt::format("--omega-b {}: must be in (0, 1]", halo.gas_fraction));
}

// White & Frenk's cooled gas over a range of halo masses (TW95 Fig 12), with the [cooling]
// and [gas] keys of an input file (or the defaults) but without a UV background.
int white_frenk_command(const std::string& input, const std::vector<std::string>& sets,
                        const std::string& out, onion::analysis::WhiteFrenkHalo halo, double from,
                        double to, double step) {
  const onion::Options opts =
      input.empty() ? onion::default_options(sets) : onion::load_options(input, sets);
  if (opts.cooling.uvb != onion::UvbKind::none)
    throw onion::InputError(
        "white-frenk: [cooling] uvb must be \"none\" (t_cool ~ r^2 holds only without it)");
  check_white_frenk_range(halo, from, to, step);
  halo.hubble0_km_s_Mpc = opts.cosmology.h0;
  const auto cooling = onion::cooling::make_cooling_model(opts.cooling, opts.gas.gamma);
  std::ostringstream csv;
  onion::analysis::write_white_frenk(csv, halo, *cooling, from, to, step);
  write_output("--out", out, csv.str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto started = onion::sim::WallLimit::Clock::now();  // a job's clock runs from here
  CLI::App app{
      "onion: spherical collapse of gas and dark matter, shell by shell "
      "(Thoul & Weinberg 1995 and beyond)"};
  const onion::BuildInfo& build = onion::build_info();
  app.set_version_flag(
      "--version", fmt::format("onion {}\ngit commit: {}\nbuild: {}, {}, sanitizers {}\n"
                               "libraries: {}, CLI11 {}",
                               build.version, build.git_commit, build.build_type, build.compiler,
                               build.sanitizers, onion::library_versions(), CLI11_VERSION));
  app.require_subcommand(1);

  std::string input, out;
  std::vector<std::string> sets;
  CLI::App* run = app.add_subcommand("run", "run one simulation from an input file");
  RunArguments run_args;
  add_run_options(*run, run_args);

  long count = 2;
  CLI::App* modes =
      app.add_subcommand("modes", "radial modes of the relaxed polytrope of an input file (JSON)");
  modes->add_option("input", input, "input file (TOML)")->required();
  modes->add_option("--set", sets, "override a key: --set section.key=value (repeatable)")
      ->allow_extra_args(false);
  modes->add_option("--count", count, "number of modes")->check(CLI::Range(1, 50));

  CLI::App* keys = app.add_subcommand("keys", "print every input key as a markdown table");

  onion::cooling::CoolingCurveRequest curve;
  std::string uvb_file, config;
  CLI::App* cooling_curve = app.add_subcommand(
      "cooling-curve", "cooling and heating rates, abundances and mu against T (CSV; Fig 1)");
  cooling_curve->add_option("--nH", curve.n_H, "hydrogen density, cm^-3 (default 1)");
  cooling_curve->add_option("--z", curve.z, "redshift (default 0)");
  cooling_curve->add_option(
      "--uvb", uvb_file, "UV background table (TREECOOL layout); sets [cooling] uvb = \"table\"");
  cooling_curve->add_option("--T-min", curve.t_min, "lowest temperature, K (default 1e3)");
  cooling_curve->add_option("--T-max", curve.t_max, "highest temperature, K (default 1e9)");
  cooling_curve->add_option("--points-per-dex", curve.points_per_dex,
                            "temperatures per decade (default 100)");
  cooling_curve->add_option("--config", config, "input file whose [cooling] and [gas] keys to use");
  cooling_curve->add_option("--set", sets, "override a key: --set cooling.key=value (repeatable)")
      ->allow_extra_args(false);
  cooling_curve->add_option("--out", out, "CSV file (default: stdout)");

  onion::CosmologyRequest cosmology_request;
  CLI::App* cosmology = app.add_subcommand(
      "cosmology", "the background of a peak run against redshift: t, H, D, f, Delta_vir (CSV)");
  cosmology->add_option("--z-min", cosmology_request.z_min, "lowest redshift (default 0)");
  cosmology->add_option("--z-max", cosmology_request.z_max, "highest redshift (default 30)");
  cosmology->add_option("--points", cosmology_request.points,
                        "redshifts, equally spaced in ln(1 + z) (default 100)");
  cosmology->add_option("--config", config, "input file whose [cosmology] keys to use");
  cosmology->add_option("--set", sets, "override a key: --set cosmology.key=value (repeatable)")
      ->allow_extra_args(false);
  cosmology->add_option("--out", out, "CSV file (default: stdout)");

  onion::energy::ParcelRequest parcel_request;
  CLI::App* parcel = app.add_subcommand(
      "parcel", "one gas parcel cooled through an energy integrator (CSV: t, T, u, rho, ...)");
  parcel->add_option("--nH", parcel_request.n_H, "initial hydrogen density, cm^-3 (default 1)");
  parcel->add_option("--T-start", parcel_request.T0, "initial temperature, K (default 1e6)");
  parcel->add_option("--T-end", parcel_request.T_end, "stop once T <= this, K (default 1.1e4)");
  parcel->add_option("--t-stop", parcel_request.t_stop,
                     "also stop at this time, s (default: none)");
  parcel->add_option("--integrator", parcel_request.integrator.name,
                     "explicit, cvode or arkode-imex (default explicit)");
  parcel->add_option("--dt", parcel_request.dt,
                     "step, in units of the initial cooling time (default 0.01); explicit also "
                     "obeys eq (21) with [scheme] c_cool");
  parcel->add_option("--rtol", parcel_request.integrator.rtol, "relative tolerance (default 1e-6)");
  parcel->add_option("--atol", parcel_request.integrator.atol_rel,
                     "absolute tolerance, relative to u at the start of each step (default 1e-8)");
  std::string parcel_mode = "isochoric";
  parcel->add_option("--mode", parcel_mode,
                     "isochoric, or isobaric (compressed to keep p, with its P dV work)");
  parcel->add_option("--z", parcel_request.z, "redshift (default 0)");
  parcel->add_option("--config", config,
                     "input file whose [cooling], [gas], [scheme] and [units] keys to use");
  parcel->add_option("--set", sets, "override a key: --set section.key=value (repeatable)")
      ->allow_extra_args(false);
  parcel->add_option("--out", out, "CSV file (default: stdout)");

  double similarity_gamma = 5.0 / 3.0;
  std::string trajectory_out;
  CLI::App* similarity = app.add_subcommand(
      "similarity",
      "Bertschinger's self-similar shocked infall: V, D, P, M against lambda (CSV; TW95 Figs 3-4)");
  similarity->add_option("--gamma", similarity_gamma,
                         "adiabatic index, in (4/3, 100] (default 5/3)");
  similarity->add_option("--out", out, "profile CSV (default: stdout)");
  similarity->add_option("--trajectory", trajectory_out,
                         "CSV of one shell's r/r'_ta against t/t_ta (Fig 3)");

  onion::analysis::WhiteFrenkHalo halo;
  double wf_from = 7.0, wf_to = 17.0, wf_step = 0.25;
  CLI::App* white_frenk = app.add_subcommand(
      "white-frenk",
      "White & Frenk (1991) cooled gas mass of isothermal halos against mass (CSV; TW95 Fig 12)");
  white_frenk->add_option("--from", wf_from, "log10 of the smallest total mass, M_sun (default 7)");
  white_frenk->add_option("--to", wf_to, "log10 of the largest total mass, M_sun (default 17)");
  white_frenk->add_option("--step", wf_step, "step in log10 mass (default 0.25)");
  white_frenk->add_option("--z", halo.z, "redshift (default 0)");
  white_frenk->add_option("--omega-b", halo.gas_fraction, "gas fraction f_g = Omega_b (default 1)");
  white_frenk->add_option("--config", config,
                          "input file whose [cooling], [gas] and [cosmology] h0 keys to use");
  white_frenk->add_option("--set", sets, "override a key: --set section.key=value (repeatable)")
      ->allow_extra_args(false);
  white_frenk->add_option("--out", out, "CSV file (default: stdout)");

  onion::sweep::SweepCommand sweep_command;
  std::string sweep_file;
  unsigned sweep_jobs = 0;
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "a grid of runs of one input file, in parallel, resumable; results in OUT/results.csv");
  sweep
      ->add_option("file", sweep_file,
                   "sweep file (TOML: [sweep] input, [sweep.vary], [sweep.set])")
      ->required();
  sweep->add_option("--out", out,
                    "output folder (default: [sweep] out, or the sweep file's stem beside it)");
  sweep
      ->add_option("--jobs", sweep_jobs,
                   "runs at once (default: [sweep] jobs, or the number of cores)")
      ->check(CLI::Range(1, 4096));
  sweep->add_flag("--retry-failed", sweep_command.retry_failed,
                  "run failed runs again instead of keeping them");
  sweep->add_flag("--quiet", sweep_command.quiet, "no progress lines");
  sweep->add_flag("--plan", sweep_command.plan_only,
                  "write tasks.txt, results.csv and slurm.sh (a Slurm job array of the runs "
                  "not finished yet) and run nothing");
  bool sweep_mpi = false;
  sweep
      ->add_flag("--mpi", sweep_mpi,
                 "under mpirun -n N (N >= 2): rank 0 hands the runs out one at a time to the "
                 "N - 1 others, which run them in-process; the same results.csv and runs as a "
                 "local sweep")
      ->excludes("--jobs")
      ->excludes("--plan");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // Under an MPI launcher every rank parses the same line.
    if (mpi_place().rank != 0) leave_it_to_rank_0();
    return parse_error_exit(e);
  }
  return exit_code_of([&] {
    if (*run) {
      refuse_under_mpi("onion run",
                       "run it without mpirun (many runs over many machines: mpirun onion sweep "
                       "--mpi, or onion sweep --plan)");
      return run_subcommand(run_args, started);
    }
    if (*modes) return modes_command(input, sets, count);
    if (*cooling_curve) return cooling_curve_command(config, sets, uvb_file, out, curve);
    if (*similarity) return similarity_command(similarity_gamma, out, trajectory_out);
    if (*sweep) {
      sweep_command.file = sweep_file;
      if (!out.empty()) sweep_command.out = out;
      if (sweep_jobs > 0) sweep_command.jobs = sweep_jobs;
      if (sweep_mpi) return mpi_sweep(sweep_command);
      refuse_under_mpi("onion sweep without --mpi",
                       "add --mpi to share the runs out over the ranks");
      return onion::sweep::run_sweep(sweep_command);
    }
    if (*parcel) return parcel_command(config, sets, out, parcel_mode, parcel_request);
    if (*cosmology) {
      write_output("--out", out, onion::cosmology_csv(config, sets, cosmology_request));
      return 0;
    }
    if (*white_frenk) return white_frenk_command(config, sets, out, halo, wf_from, wf_to, wf_step);
    if (*keys) fmt::print("{}", onion::key_table_markdown());
    return 0;
  });
}
