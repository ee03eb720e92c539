#pragma once
// The child processes of a sweep: started with fork/execv, reaped with waitpid, and a wait that
// also returns when the sweep itself is asked to stop (SIGINT, SIGTERM, SIGHUP).
#include <sys/types.h>

#include <csignal>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace onion::sweep_detail {

struct Exited {
  pid_t pid;
  int code;    // exit code, or -1 when killed by a signal
  int signal;  // the signal that killed it, or 0
};
struct Interrupted {
  int signal;
};

// While one exists, SIGCHLD, SIGINT, SIGTERM and SIGHUP are blocked in this process and taken only
// by wait(), so that none is lost between a check and a sleep. Children start with the
// signal mask the process had before, and die with it (PR_SET_PDEATHSIG): a sweep killed
// with SIGKILL leaves no run behind that would write into a folder the next sweep reuses.
// The destructor terminates and reaps every child still running. Not thread-safe; one at a
// time per process.
class ChildProcesses {
 public:
  ChildProcesses();
  ~ChildProcesses();
  ChildProcesses(const ChildProcesses&) = delete;
  ChildProcesses& operator=(const ChildProcesses&) = delete;

  // Runs `executable` with `argv` (argv[0] included) in folder `cwd`, its stdout and stderr
  // appended to `log`. Throws std::runtime_error if fork fails; a failed exec shows as exit
  // code 127 with the reason in `log`.
  pid_t start(const std::filesystem::path& executable, const std::vector<std::string>& argv,
              const std::filesystem::path& cwd, const std::filesystem::path& log);

  // The next child to exit, or the next SIGINT, SIGTERM or SIGHUP, whichever comes first; a stop
  // request that is already pending wins over exits, so that children killed by the same
  // Ctrl-C are not mistaken for failed runs. Needs a child running (std::logic_error).
  std::variant<Exited, Interrupted> wait();

  // SIGTERM to every running child.
  void terminate_all() const;

  [[nodiscard]] std::size_t running() const { return running_.size(); }

 private:
  sigset_t blocked_{};
  sigset_t old_mask_{};
  struct sigaction old_chld_ {};
  pid_t parent_ = 0;
  std::set<pid_t> running_;

  std::optional<Exited> reap();
};

}  // namespace onion::sweep_detail
