// `onion sweep --mpi`: rank 0 runs the sweep with a Launcher whose tasks are the other ranks;
// each of those waits for a task, runs it in-process and answers with its exit code.
#include "mpi_sweep.hpp"

#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "launcher.hpp"
#include "onion/core/error.hpp"
#include "onion/sim/stop_request.hpp"

namespace onion::sweep {
namespace fs = std::filesystem;

namespace {

constexpr int lead_rank = 0;
constexpr int task_tag = 1;  // lead -> worker: a task (task_text)
constexpr int done_tag = 2;  // worker -> lead: its exit code
constexpr int stop_tag = 3;  // lead -> worker: the sweep's exit code, and no more tasks

// How long a rank waiting for a message sleeps between looks. Open MPI's blocking receive
// spins: on a machine with fewer cores than ranks (3 ranks on 2 cores in the suite) the
// waiting ranks would take the runs' cores.
constexpr timespec poll_interval{0, 10'000'000};

class MpiSession {
 public:
  MpiSession() {
    if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("MPI_Init failed");
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

// The folder a task runs in, its log, then its argv, each ended by '\0'.
std::string task_text(const std::vector<std::string>& argv, const fs::path& cwd,
                      const fs::path& log) {
  std::string text = cwd.string() + '\0' + log.string() + '\0';
  for (const std::string& word : argv) text += word + '\0';
  return text;
}

std::vector<std::string> words_of(const std::string& text) {
  std::vector<std::string> words;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = text.find('\0', begin);
    words.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return words;
}

void send_int(int value, int rank, int tag) {
  MPI_Send(&value, 1, MPI_INT, rank, tag, MPI_COMM_WORLD);
}

int receive_int(const MPI_Status& probed) {
  int value = 0;
  MPI_Recv(&value, 1, MPI_INT, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return value;
}

std::string receive_text(const MPI_Status& probed) {
  int size = 0;
  MPI_Get_count(&probed, MPI_CHAR, &size);
  std::string text(static_cast<std::size_t>(size), '\0');
  MPI_Recv(text.data(), size, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

// A message from `source` with `tag` if one has arrived.
std::optional<MPI_Status> arrived(int source, int tag) {
  int flag = 0;
  MPI_Status status{};
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status);
  return flag ? std::optional(status) : std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Rank 0

// The tasks of the sweep, one per rank but this one; a task's id is its rank. SIGINT, SIGTERM
// and SIGHUP are blocked while it exists and taken by wait(), as ChildProcesses takes them.
class Ranks final : public sweep_detail::Launcher {
 public:
  explicit Ranks(int size) {
    for (int rank = 1; rank < size; ++rank) idle_.push_back(rank);
    sigemptyset(&stop_);
    for (const int signal : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&stop_, signal);
    if (sigprocmask(SIG_BLOCK, &stop_, &old_mask_) != 0)
      throw std::runtime_error(fmt::format("cannot block signals: {}", std::strerror(errno)));
  }
  ~Ranks() override { sigprocmask(SIG_SETMASK, &old_mask_, nullptr); }

  // To the rank that has waited longest since its last task.
  int start(const std::vector<std::string>& argv, const fs::path& cwd,
            const fs::path& log) override {
    if (idle_.empty()) throw std::logic_error("Ranks::start with every rank busy");
    const int rank = idle_.front();
    idle_.pop_front();
    const std::string text = task_text(argv, cwd, log);
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, rank, task_tag, MPI_COMM_WORLD);
    busy_.insert(rank);
    return rank;
  }

  std::variant<sweep_detail::Exited, sweep_detail::Interrupted> wait() override {
    if (busy_.empty()) throw std::logic_error("Ranks::wait with no task running");
    const timespec now{0, 0};
    for (;;) {
      if (const int sig = sigtimedwait(&stop_, nullptr, &now); sig > 0)
        return sweep_detail::Interrupted{sig};
      if (const auto done = arrived(MPI_ANY_SOURCE, done_tag)) {
        const int code = receive_int(*done);
        busy_.erase(done->MPI_SOURCE);
        idle_.push_back(done->MPI_SOURCE);
        return sweep_detail::Exited{done->MPI_SOURCE, code, 0};
      }
      if (const int sig = sigtimedwait(&stop_, nullptr, &poll_interval); sig > 0)
        return sweep_detail::Interrupted{sig};
    }
  }

  // Nothing to send: a run in another process, maybe on another machine, stops only on a
  // signal of its own, and mpirun passes a Ctrl-C or SIGTERM on to every rank. A signal to
  // rank 0 alone stops the hand-out; the runs under way finish.
  void terminate_all() override {}

  [[nodiscard]] std::size_t running() const override { return busy_.size(); }

 private:
  std::deque<int> idle_;
  std::set<int> busy_;
  sigset_t stop_{};
  sigset_t old_mask_{};
};

// Every worker told that the sweep is over, and with which exit code.
void dismiss(int size, int code) {
  for (int rank = 1; rank < size; ++rank) send_int(code, rank, stop_tag);
}

// An error is reported before the workers hear of it: mpirun ends the job as soon as one of
// them exits with an error code.
int lead(const SweepCommand& command, int size, const Guard& guard) {
  const sweep_detail::Engine engine{[size] { return std::make_unique<Ranks>(size); },
                                    static_cast<unsigned>(size - 1)};
  const int code = guard([&] { return sweep_detail::run_sweep(command, engine); });
  dismiss(size, code);
  return code;
}

// ---------------------------------------------------------------------------------------------
// The other ranks

// stdout and stderr appended to a file while it exists, as a local sweep's child has them.
class OutputTo {
 public:
  explicit OutputTo(int fd) : saved_out_(::dup(STDOUT_FILENO)), saved_err_(::dup(STDERR_FILENO)) {
    flush();
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
  }
  ~OutputTo() {
    flush();
    ::dup2(saved_out_, STDOUT_FILENO);
    ::dup2(saved_err_, STDERR_FILENO);
    ::close(saved_out_);
    ::close(saved_err_);
  }
  OutputTo(const OutputTo&) = delete;
  OutputTo& operator=(const OutputTo&) = delete;

 private:
  int saved_out_, saved_err_;
  static void flush() {
    std::cout.flush();
    std::fflush(stdout);
    std::fflush(stderr);
  }
};

// A task, from the folder it names; 127 if it cannot start there, as a child that cannot
// exec exits.
int run_task(const RunInProcess& run, const std::vector<std::string>& words) {
  if (words.size() < 3) throw std::logic_error("an MPI task without a command line");
  std::error_code ec;
  fs::current_path(words[0], ec);
  const int fd = ::open(words[1].c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (ec || fd < 0) {
    if (fd >= 0) ::close(fd);
    return 127;
  }
  const OutputTo output(fd);
  ::close(fd);
  return run({words.begin() + 2, words.end()});
}

int serve(const RunInProcess& run) {
  // A stop signal that mpirun passes on while this rank waits is kept for its next run,
  // which then stops at its first step, rather than ending the rank (and the job with it).
  sim::catch_stop_signals();
  for (;;) {
    std::optional<MPI_Status> message;
    while (!(message = arrived(lead_rank, MPI_ANY_TAG))) nanosleep(&poll_interval, nullptr);
    if (message->MPI_TAG == stop_tag) return receive_int(*message);
    const int code = run_task(run, words_of(receive_text(*message)));
    send_int(code, lead_rank, done_tag);
  }
}

}  // namespace

int run_sweep_mpi(const SweepCommand& command, const RunInProcess& run, const Guard& guard) {
  const MpiSession session;
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2)
    throw InputError(
        "--mpi needs 2 or more ranks (rank 0 hands the runs out, the others run them): use "
        "mpirun -n N with N >= 2, or onion sweep without --mpi");
  return rank == lead_rank ? lead(command, size, guard) : serve(run);
}

}  // namespace onion::sweep
