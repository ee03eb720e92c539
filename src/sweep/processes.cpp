#include "processes.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace onion::sweep_detail {

namespace {

// SIGCHLD's default action is to discard it; with a handler installed it stays pending while
// blocked, for sigwaitinfo to take, on every POSIX system and not only on Linux.
void ignore_signal(int) {}

}  // namespace

ChildProcesses::ChildProcesses(std::filesystem::path executable)
    : executable_(std::move(executable)), parent_(::getpid()) {
  sigemptyset(&blocked_);
  sigaddset(&blocked_, SIGCHLD);
  sigaddset(&blocked_, SIGINT);
  sigaddset(&blocked_, SIGTERM);
  sigaddset(&blocked_, SIGHUP);
  if (sigprocmask(SIG_BLOCK, &blocked_, &old_mask_) != 0)
    throw std::runtime_error(fmt::format("cannot block signals: {}", std::strerror(errno)));
  struct sigaction chld {};
  chld.sa_handler = ignore_signal;
  sigemptyset(&chld.sa_mask);
  sigaction(SIGCHLD, &chld, &old_chld_);
}

ChildProcesses::~ChildProcesses() {
  terminate_all();
  for (const pid_t pid : running_) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  sigaction(SIGCHLD, &old_chld_, nullptr);
  sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
}

int ChildProcesses::start(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                          const std::filesystem::path& log) {
  // Everything the child needs is made before fork: between fork and exec only
  // async-signal-safe calls are allowed.
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string exe = executable_.string(), dir = cwd.string(), log_file = log.string();
  const std::string exec_failed = fmt::format("onion sweep: cannot execute {}\n", exe);

  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(fmt::format("cannot start a run: fork: {}", std::strerror(errno)));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent_) ::_exit(127);  // the sweep died before prctl took effect
    const int fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0 || ::chdir(dir.c_str()) != 0 || ::dup2(fd, STDOUT_FILENO) < 0 ||
        ::dup2(fd, STDERR_FILENO) < 0)
      ::_exit(127);
    ::close(fd);
    sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
    ::execv(exe.c_str(), args.data());
    [[maybe_unused]] const ssize_t ignored =
        ::write(STDERR_FILENO, exec_failed.data(), exec_failed.size());
    ::_exit(127);
  }
  running_.insert(pid);
  return pid;
}

std::optional<Exited> ChildProcesses::reap() {
  for (const pid_t pid : running_) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) != pid) continue;
    running_.erase(pid);
    if (WIFSIGNALED(status)) return Exited{pid, -1, WTERMSIG(status)};
    return Exited{pid, WEXITSTATUS(status), 0};
  }
  return std::nullopt;
}

std::variant<Exited, Interrupted> ChildProcesses::wait() {
  if (running_.empty()) throw std::logic_error("ChildProcesses::wait with no child running");
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGHUP);
  const timespec now{0, 0};
  for (;;) {
    if (const int sig = sigtimedwait(&stop, nullptr, &now); sig > 0) return Interrupted{sig};
    if (const auto exited = reap()) return *exited;
    // Asleep until a signal of the blocked set arrives; SIGCHLD means look again (several
    // exits may have merged into one signal, and an exit may already have been reaped).
    const int sig = sigwaitinfo(&blocked_, nullptr);
    if (sig != SIGCHLD) return Interrupted{sig};
  }
}

void ChildProcesses::terminate_all() {
  for (const pid_t pid : running_) ::kill(pid, SIGTERM);
}

}  // namespace onion::sweep_detail
