#pragma once
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "onion/setup/config.hpp"

// `onion sweep FILE.toml`: a grid of runs of one base input file, each an independent task
// (`onion run BASE --out OUT/runs/<name> --set ...`, a process of its own with its own output
// folder), run a few at a time on this machine, resumed where it stopped, and summed up in one
// table, OUT/results.csv. Because every task is one command line in OUT/tasks.txt, any batch
// engine can run the same sweep over many machines instead.
namespace onion::sweep {

// One input key given one value: `spec` is the key of the registry (setup/config.hpp) and
// `value` has its kind; `where` is "sweep.toml:7", for messages.
struct Setting {
  const KeySpec* spec = nullptr;
  KeyValue value;
  std::string where;
};

// One key of [sweep.vary] and its values, in grid order.
struct Axis {
  const KeySpec* spec = nullptr;
  std::vector<KeyValue> values;
  std::string where;
};

struct SweepFile {
  std::filesystem::path file;
  std::filesystem::path input;  // [sweep] input, resolved against the sweep file's folder
  std::filesystem::path out;    // [sweep] out (resolved), or the sweep file's stem beside it
  unsigned jobs = 1;            // [sweep] jobs, or the number of online cores
  std::vector<Setting> fixed;   // [sweep.set]
  std::vector<Axis> axes;       // [sweep.vary], in the order of the file
};

// Reads and checks a sweep file; throws InputError with one line naming the file, the line,
// the key, the value and what is allowed. Values of path keys are resolved against the sweep
// file's folder, canonically. The runs' options are checked later, by plan() in run_sweep.
SweepFile read_sweep_file(const std::filesystem::path& file);

// "section.key", as --set takes it.
std::string dotted_name(const KeySpec& spec);

// One run of the grid.
struct Run {
  std::size_t index = 0;
  std::string name;               // folder under OUT/runs, e.g. "0007_peak.filter_mass=1e+09"
  std::vector<KeyValue> values;   // one per axis
  std::vector<Setting> settings;  // [sweep.set], then one per axis
};

// The Cartesian product of the axes, the first axis varying slowest (nested loops in the
// order of the file). Throws InputError beyond max_runs.
std::vector<Run> expand_grid(const SweepFile& sweep);
inline constexpr std::size_t max_runs = 100000;

// The index, zero-padded so that names sort in grid order, then key=value per axis, e.g.
// "0007_peak.filter_mass=1e+09_peak.z_c=2". Characters that do not belong in a file name
// become '-'.
std::string run_name(std::size_t index, std::size_t count, const std::vector<Axis>& axes,
                     const std::vector<KeyValue>& values);

// "section.key=value" with the value in TOML syntax, as `onion run --set` takes it; a path is
// written relative to `base` (the folder the command runs in) unless `base` is empty.
// Paths are compared canonically (symbolic links resolved), as read_sweep_file stores them.
std::string override_text(const Setting& setting, const std::filesystem::path& base = {});

// What results.csv takes from a run's summary.json.
struct RunRecord {
  std::string status;  // "ok" or "failed"
  long steps = 0;
  double wall_seconds = 0.0;
  double energy_error = 0.0;
  double shocked = 0.0;  // shell_masses, code units
  double cooled = 0.0;
  double cooled_within_dynamical_time = 0.0;
  double gas = 0.0;
  double unit_msun = 0.0;
  std::optional<double> z;  // final redshift, cosmological runs only
  // V_c (km/s) at the collapse redshift and at the end (summary.json "virial"), where found
  std::optional<double> v_c_collapse, v_c_end;
};

// Nothing if the file is missing, not JSON or lacks one of the fields above.
std::optional<RunRecord> read_run_record(const std::filesystem::path& summary_json);

// The resolved input a run recorded (/config of its run.h5); nothing if unreadable.
std::optional<std::string> recorded_config(const std::filesystem::path& run_h5);

// Whether run.h5 and any part files in the run folder `dir` open (HDF5 refuses a truncated
// file): a finished run with a damaged output is not kept.
bool outputs_whole(const std::filesystem::path& dir);

// One row of results.csv. `origin`: "ran" (from scratch by this sweep), "restarted" (from its
// checkpoint by this sweep), "kept" (finished by an earlier sweep) or "" (not finished).
struct ResultRow {
  std::string status = "pending";  // "pending", "ok" or "failed"
  std::string origin;
  std::optional<RunRecord> record;
};

// The table, one row per run in grid order: name, the axes' values, status, origin, steps,
// wall_seconds, energy_error, M_s, M_c and M_c_dyn in solar masses (*_msun) and in code units,
// M_gas and unit_msun, and the final z when `with_z`.
std::string results_csv(const std::vector<Axis>& axes, const std::vector<Run>& runs,
                        const std::vector<ResultRow>& rows, bool with_z);

struct SweepCommand {
  std::filesystem::path file;
  std::optional<std::filesystem::path> out;  // --out, over [sweep] out
  std::optional<unsigned> jobs;              // --jobs, over [sweep] jobs
  bool retry_failed = false;                 // run failed runs again instead of keeping them
  bool quiet = false;                        // no progress lines
  // --plan: write OUT/tasks.txt, OUT/results.csv and OUT/slurm.sh (a job array over the runs
  // not finished yet) and run nothing; `onion sweep` again collects what the tasks wrote.
  bool plan_only = false;
  // The onion to run each task with; /proc/self/exe is the running program itself, even if
  // its file is rebuilt during the sweep.
  std::filesystem::path executable = "/proc/self/exe";
};

// Runs the sweep (or, with plan_only, writes its plan); returns the exit code: 0 when every run is
// ok, 1 when some failed, 128 + the signal when SIGINT or SIGTERM stopped it (runs finished so far
// are kept; running the same command again resumes). Throws InputError for a bad sweep file or a
// bad run input, before anything runs.
int run_sweep(const SweepCommand& command);

}  // namespace onion::sweep
