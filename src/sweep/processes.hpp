#pragma once
// The child processes of a local sweep: started with fork/execv, reaped with waitpid, and a wait
// that also returns when the sweep itself is asked to stop (SIGINT, SIGTERM, SIGHUP).
#include <sys/types.h>

#include <csignal>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "launcher.hpp"

namespace onion::sweep_detail {

// While one exists, SIGCHLD, SIGINT, SIGTERM and SIGHUP are blocked in this process and taken only
// by wait(), so that none is lost between a check and a sleep. Children start with the
// signal mask the process had before, and die with it (PR_SET_PDEATHSIG): a sweep killed
// with SIGKILL leaves no run behind that would write into a folder the next sweep reuses.
// The destructor terminates and reaps every child still running. Not thread-safe; one at a
// time per process.
class ChildProcesses final : public Launcher {
 public:
  // Each task runs `executable` with the task's argv; its id is the child's pid.
  explicit ChildProcesses(std::filesystem::path executable);
  ~ChildProcesses() override;

  // Throws std::runtime_error if fork fails; a failed exec shows as exit code 127 with the
  // reason in `log`.
  int start(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
            const std::filesystem::path& log) override;

  // A stop request that is already pending wins over exits, so that children killed by the
  // same Ctrl-C are not mistaken for failed runs.
  std::variant<Exited, Interrupted> wait() override;

  // SIGTERM to every running child.
  void terminate_all() override;

  [[nodiscard]] std::size_t running() const override { return running_.size(); }

 private:
  std::filesystem::path executable_;
  sigset_t blocked_{};
  sigset_t old_mask_{};
  struct sigaction old_chld_ {};
  pid_t parent_ = 0;
  std::set<pid_t> running_;

  std::optional<Exited> reap();
};

}  // namespace onion::sweep_detail
