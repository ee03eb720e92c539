#pragma once
// Who runs a sweep's tasks: child processes on this machine (run_sweep), or the other ranks of
// an MPI job (mpi_sweep.cpp, in the command-line program only). The sweep itself (what to run,
// resume, results.csv, progress) is the same for both.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "onion/sweep/sweep.hpp"

namespace onion::sweep_detail {

struct Exited {
  int id;      // what Launcher::start returned for the task
  int code;    // exit code, or -1 when killed by a signal
  int signal;  // the signal that killed it, or 0
};
struct Interrupted {
  int signal;
};

class Launcher {
 public:
  Launcher() = default;
  virtual ~Launcher() = default;
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;

  // Starts the task `argv` (an `onion run` command line, argv[0] "onion") in folder `cwd`, its
  // stdout and stderr appended to `log`; returns an id for it.
  virtual int start(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                    const std::filesystem::path& log) = 0;

  // The next task to end, or the next SIGINT, SIGTERM or SIGHUP to the sweep, whichever comes
  // first; a stop request already pending wins. Needs a task running (std::logic_error).
  virtual std::variant<Exited, Interrupted> wait() = 0;

  // Asks every task running to stop as an interrupted `onion run` stops.
  virtual void terminate_all() = 0;

  [[nodiscard]] virtual std::size_t running() const = 0;
};

// How a sweep runs its tasks: by the launcher `launch` makes (once the sweep is checked and
// planned, right before the first task starts), `slots` at a time, or [sweep] jobs / --jobs
// at a time if not given.
struct Engine {
  std::function<std::unique_ptr<Launcher>()> launch;
  std::optional<unsigned> slots;
};

int run_sweep(const sweep::SweepCommand& command, const Engine& engine);

}  // namespace onion::sweep_detail
