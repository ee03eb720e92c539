// `onion sweep`: checks every run up front, decides which to keep from an earlier sweep, runs
// the others a few at a time (as child processes, or on the ranks of an MPI job) and keeps
// OUT/results.csv up to date.
#include "onion/sweep/sweep.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "launcher.hpp"
#include "onion/core/error.hpp"
#include "onion/io/folder_lock.hpp"
#include "onion/io/text_file.hpp"
#include "onion/problems/problem.hpp"
#include "onion/sim/stop_request.hpp"
#include "processes.hpp"

namespace onion::sweep {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Checking the runs before any starts

std::vector<std::string> overrides_of(const std::vector<Setting>& settings) {
  std::vector<std::string> out;
  for (const Setting& s : settings) out.push_back(override_text(s));
  return out;
}

// A value out of range for its key is reported at its line of the sweep file. load_options
// checks each --set value as it applies it, before any check across keys, so an error that
// names this override is the value's own; any other (a clash with another key, which another
// run of the grid may not have) is left to the check of whole runs. `table`: "sweep.set" or
// "sweep.vary"; `before`: the settings applied first.
void check_value(const fs::path& input, const std::vector<Setting>& before, const Setting& setting,
                 std::string_view table) {
  std::vector<Setting> settings = before;
  settings.push_back(setting);
  const std::string label = "--set " + override_text(setting) + ": ";
  try {
    load_options(input, overrides_of(settings));
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.starts_with(label))
      throw InputError(fmt::format("{}: [{}] {} = {}: {}", setting.where, table,
                                   dotted_name(*setting.spec), format_key_value(setting.value),
                                   message.substr(label.size())));
  }
}

Options run_options(const SweepFile& sweep, const Run& run) {
  try {
    return load_options(sweep.input, overrides_of(run.settings));
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: run {}: {}", sweep.file.string(), run.name, e.what()));
  }
}

// The resolved input the run records in run.h5 /config when the sweep runs it: the sweep
// runs it with --quiet, which turns the progress line off, and --out runs/<name> from OUT.
std::string expected_config(Options options, const Run& run) {
  options.output.progress = false;
  options.output.dir = (fs::path("runs") / run.name).string();
  return to_toml(options);
}

// ---------------------------------------------------------------------------------------------
// What each run needs

enum class Start { keep, fresh, restart };

struct Task {
  Start start = Start::fresh;
  fs::path dir;  // OUT/runs/<name>
};

// A run finished earlier is kept if it ran the same input and its outputs are whole; a run
// that failed stays failed unless asked to retry; a run cut short (killed, or interrupted by
// a signal) continues from its checkpoint if it wrote one.
Start plan_start(const fs::path& dir, const std::string& expected, bool retry_failed,
                 ResultRow& row) {
  std::optional<RunRecord> record = read_run_record(dir / "summary.json");
  if (record && record->status == "interrupted") record.reset();
  if (record && recorded_config(dir / "run.h5") == expected) {
    if (!outputs_whole(dir)) return Start::fresh;
    if (record->status == "ok" || !retry_failed) {
      row = {record->status == "ok" ? "ok" : "failed", "kept", record};
      return Start::keep;
    }
    return Start::fresh;
  }
  std::error_code ec;
  if (!record && fs::exists(dir / "checkpoint.h5", ec)) return Start::restart;
  return Start::fresh;
}

// ---------------------------------------------------------------------------------------------
// Command lines

// Single quotes for the shell around anything beyond plain words.
std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_./=+-:,@%") == std::string::npos)
    return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Run from OUT: `onion run BASE --out runs/<name> --set ... --quiet`, or with --restart
// runs/<name> to continue from the checkpoint there. argv[0] is "onion".
std::vector<std::string> run_command(const fs::path& input_from_out, const fs::path& out,
                                     const Run& run, Start start) {
  std::vector<std::string> argv = {"onion", "run", input_from_out.string(),
                                   start == Start::restart ? "--restart" : "--out",
                                   (fs::path("runs") / run.name).string()};
  for (const Setting& s : run.settings) {
    argv.emplace_back("--set");
    argv.push_back(override_text(s, out));
  }
  argv.emplace_back("--quiet");
  return argv;
}

// One line per run, for sh from OUT: its folder made, then `onion run` by the onion that
// wrote the line (a bare `onion` may be no onion at all on a batch node), its stderr kept in
// the folder as the sweep's own runs keep it.
std::string tasks_text(const fs::path& onion, const fs::path& input_from_out, const fs::path& out,
                       const std::vector<Run>& runs) {
  std::string text;
  for (const Run& run : runs) {
    std::vector<std::string> command = run_command(input_from_out, out, run, Start::fresh);
    command.front() = onion.string();
    std::vector<std::string> words;
    for (const std::string& word : command) words.push_back(shell_word(word));
    const std::string folder = shell_word((fs::path("runs") / run.name).string());
    text += fmt::format("mkdir -p {} && exec {} 2> {}/stderr.txt\n", folder, fmt::join(words, " "),
                        folder);
  }
  return text;
}

// "1,3,5-9": the 1-based lines of `pending`, ascending, as sbatch --array takes them.
std::string array_ranges(const std::vector<std::size_t>& pending) {
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < pending.size();) {
    std::size_t end = k;
    while (end + 1 < pending.size() && pending[end + 1] == pending[end] + 1) ++end;
    parts.push_back(end == k ? fmt::format("{}", pending[k] + 1)
                             : fmt::format("{}-{}", pending[k] + 1, pending[end] + 1));
    k = end + 1;
  }
  return fmt::format("{}", fmt::join(parts, ","));
}

// A Slurm job array whose task i runs line i of OUT/tasks.txt from OUT; Slurm's own output
// goes to OUT/slurm/. Only the runs the sweep would run are in the array.
std::string slurm_script(const fs::path& out, const std::string& name,
                         const std::vector<std::size_t>& pending) {
  return fmt::format(
      "#!/bin/sh\n"
      "# onion sweep --plan: one array task per line of tasks.txt not finished yet.\n"
      "# Submit with: sbatch {}/slurm.sh  (add --time, --mem, --partition as the cluster needs;\n"
      "# more than MaxArraySize tasks must be split). Then `onion sweep` on the sweep file\n"
      "# collects the results.\n"
      "#SBATCH --job-name={}\n"
      "#SBATCH --array={}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --output={}/slurm/%A_%a.out\n"
      "cd {} || exit 1\n"
      "line=$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" tasks.txt)\n"
      "exec sh -c \"$line\"\n",
      shell_word(out.string()), name, array_ranges(pending), out.string(),
      shell_word(out.string()));
}

std::string duration(double seconds) {
  if (seconds < 1.0) return "< 1 s";
  if (seconds < 90.0) return fmt::format("{:.0f} s", seconds);
  if (seconds < 5400.0)
    return fmt::format("{:.0f} min {:02.0f} s", std::floor(seconds / 60.0),
                       std::fmod(seconds, 60.0));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(seconds / 3600.0),
                     std::fmod(seconds, 3600.0) / 60.0);
}

// ---------------------------------------------------------------------------------------------
// Running

class Sweep {
 public:
  Sweep(const SweepCommand& command, const sweep_detail::Engine& engine, SweepFile sweep)
      : command_(command),
        engine_(engine),
        sweep_(std::move(sweep)),
        runs_(expand_grid(sweep_)),
        rows_(runs_.size()),
        tasks_(runs_.size()) {}

  // Every run's options are checked before anything is written or run.
  void check() {
    for (const Setting& setting : sweep_.fixed) check_value(sweep_.input, {}, setting, "sweep.set");
    for (const Axis& axis : sweep_.axes)
      for (const KeyValue& value : axis.values)
        check_value(sweep_.input, sweep_.fixed, {axis.spec, value, axis.where}, "sweep.vary");
    for (const Run& run : runs_)
      with_z_ = problems::has_redshift(run_options(sweep_, run)) || with_z_;
  }

  int execute() {
    create_folder(sweep_.out / "runs");
    // Two sweeps in one folder would run the same tasks into the same folders.
    const FolderLock lock(sweep_.out, "sweep.lock", "sweep");
    plan();
    input_from_out_ = fs::relative(sweep_.input, sweep_.out);
    write_text_atomic(sweep_.out / "tasks.txt",
                      tasks_text(onion_path(), input_from_out_, sweep_.out, runs_));
    write_results();
    if (command_.plan_only) return write_plan();
    std::deque<std::size_t> queue;
    for (std::size_t i = 0; i < runs_.size(); ++i)
      if (tasks_[i].start == Start::keep)
        ++finished_;
      else
        queue.push_back(i);
    say(fmt::format("{} runs in {}: {} finished before, {} to run, {} at once", runs_.size(),
                    sweep_.out.string(), finished_, queue.size(), sweep_.jobs));

    const std::unique_ptr<sweep_detail::Launcher> tasks = engine_.launch();
    std::map<int, std::size_t> running;
    int stopped_by = 0;
    while (tasks->running() > 0 || (stopped_by == 0 && !queue.empty())) {
      while (stopped_by == 0 && tasks->running() < sweep_.jobs && !queue.empty()) {
        running[start(*tasks, queue.front())] = queue.front();
        queue.pop_front();
      }
      const auto event = tasks->wait();
      if (const auto* stop = std::get_if<sweep_detail::Interrupted>(&event)) {
        if (stopped_by == 0) tasks->terminate_all();
        stopped_by = stop->signal;
        continue;
      }
      const auto& exited = std::get<sweep_detail::Exited>(event);
      const std::size_t i = running.at(exited.id);
      running.erase(exited.id);
      if (stopped_by != 0) continue;  // cut short: stays pending, resumed next time
      // A refused restart (exit 2: the checkpoint is unreadable or does not match) starts over.
      if (tasks_[i].start == Start::restart && exited.code == 2) {
        say(fmt::format("{}: its checkpoint was refused; running it from the start",
                        runs_[i].name));
        tasks_[i].start = Start::fresh;
        queue.push_front(i);
        continue;
      }
      finish(i, exited);
    }
    return conclude(stopped_by);
  }

 private:
  const SweepCommand& command_;
  const sweep_detail::Engine& engine_;
  SweepFile sweep_;
  std::vector<Run> runs_;
  std::vector<ResultRow> rows_;
  std::vector<Task> tasks_;
  bool with_z_ = false;
  fs::path input_from_out_;
  std::size_t finished_ = 0;  // kept or finished
  std::size_t ran_ = 0;       // finished by this sweep
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();

  // What each run needs, from what its folder holds (under the lock: no other sweep is
  // changing it). The options are loaded again rather than kept from check(): a grid of
  // thousands of runs would hold thousands of them.
  void plan() {
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      tasks_[i].dir = sweep_.out / "runs" / runs_[i].name;
      tasks_[i].start =
          plan_start(tasks_[i].dir, expected_config(run_options(sweep_, runs_[i]), runs_[i]),
                     command_.retry_failed, rows_[i]);
    }
  }

  // The program that runs the tasks, as a path a batch node can run (/proc/self/exe is this
  // process's own).
  [[nodiscard]] fs::path onion_path() const {
    std::error_code ec;
    const fs::path target = fs::read_symlink(command_.executable, ec);
    return ec ? fs::absolute(command_.executable) : target;
  }

  int write_plan() const {
    std::vector<std::size_t> pending;
    for (std::size_t i = 0; i < runs_.size(); ++i)
      if (tasks_[i].start != Start::keep) pending.push_back(i);
    fs::create_directories(sweep_.out / "slurm");
    if (pending.empty()) {
      fs::remove(sweep_.out / "slurm.sh");
    } else {
      write_text_atomic(sweep_.out / "slurm.sh",
                        slurm_script(sweep_.out, command_.file.stem().string(), pending));
    }
    fmt::print(stderr, "onion: sweep: {} runs in {}, {} to run: {}\n", runs_.size(),
               sweep_.out.string(), pending.size(),
               pending.empty()
                   ? "nothing to submit"
                   : fmt::format("sbatch {}/slurm.sh, or run the lines of tasks.txt; onion sweep "
                                 "{} again collects the results",
                                 sweep_.out.string(), command_.file.string()));
    return 0;
  }

  void say(const std::string& line) const {
    if (!command_.quiet) fmt::print(stderr, "onion: sweep: {}\n", line);
  }

  void write_results() const {
    write_text_atomic(sweep_.out / "results.csv", results_csv(sweep_.axes, runs_, rows_, with_z_));
  }

  int start(sweep_detail::Launcher& tasks, std::size_t i) {
    const Task& task = tasks_[i];
    if (task.start == Start::fresh) fs::remove_all(task.dir);  // nothing of an earlier attempt
    fs::create_directories(task.dir);
    return tasks.start(run_command(input_from_out_, sweep_.out, runs_[i], task.start), sweep_.out,
                       task.dir / "stderr.txt");
  }

  void finish(std::size_t i, const sweep_detail::Exited& exited) {
    ResultRow& row = rows_[i];
    row.record = read_run_record(tasks_[i].dir / "summary.json");
    row.origin = tasks_[i].start == Start::restart ? "restarted" : "ran";
    const bool ok = exited.code == 0 && row.record && row.record->status == "ok";
    row.status = ok ? "ok" : "failed";
    ++finished_;
    ++ran_;
    write_results();

    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    const std::size_t left = runs_.size() - finished_;
    const std::string how =
        ok ? fmt::format("ok in {:.2f} s", row.record->wall_seconds)
           : fmt::format("FAILED ({}; see runs/{}/stderr.txt)",
                         exited.signal ? fmt::format("killed by signal {}", exited.signal)
                                       : fmt::format("exit code {}", exited.code),
                         runs_[i].name);
    say(fmt::format("{}/{} done: {} {}{}", finished_, runs_.size(), runs_[i].name, how,
                    left > 0 ? "; ETA " + duration(elapsed * static_cast<double>(left) /
                                                   static_cast<double>(ran_))
                             : ""));
  }

  int conclude(int stopped_by) {
    write_results();
    const fs::path results = sweep_.out / "results.csv";
    if (stopped_by != 0) {
      fmt::print(stderr,
                 "onion: sweep: stopped by {} with {} of {} runs finished (kept); the same "
                 "command resumes\n",
                 sim::signal_name(stopped_by), finished_, runs_.size());
      return 128 + stopped_by;
    }
    std::size_t failed = 0;
    for (const ResultRow& row : rows_) failed += row.status == "failed" ? 1 : 0;
    if (failed > 0) {
      fmt::print(stderr, "onion: sweep: {} of {} runs failed; see {}\n", failed, runs_.size(),
                 results.string());
      return 1;
    }
    say(fmt::format("all {} runs ok; results in {}", runs_.size(), results.string()));
    return 0;
  }
};

}  // namespace

}  // namespace onion::sweep

namespace onion::sweep_detail {
namespace fs = std::filesystem;

int run_sweep(const sweep::SweepCommand& command, const Engine& engine) {
  sweep::SweepFile file = sweep::read_sweep_file(command.file);
  if (command.out) file.out = *command.out;
  if (command.jobs) file.jobs = *command.jobs;
  if (engine.slots) file.jobs = *engine.slots;
  // Canonical, like the path keys (read_sweep_file): the runs work in OUT and read BASE from
  // there, and what they record must match what the sweep expects.
  file.input = fs::weakly_canonical(fs::absolute(file.input));
  file.out = fs::weakly_canonical(fs::absolute(file.out));
  sweep::Sweep runner(command, engine, std::move(file));
  runner.check();
  return runner.execute();
}

}  // namespace onion::sweep_detail

namespace onion::sweep {

int run_sweep(const SweepCommand& command) {
  const sweep_detail::Engine local{
      [&] { return std::make_unique<sweep_detail::ChildProcesses>(command.executable); }, {}};
  return sweep_detail::run_sweep(command, local);
}

}  // namespace onion::sweep
