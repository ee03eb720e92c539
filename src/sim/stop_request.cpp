#include "onion/sim/stop_request.hpp"

#include <csignal>
#include <initializer_list>
#include <string>

#include <fmt/format.h>

namespace onion::sim {

namespace {

// A signal handler may only write a volatile sig_atomic_t: hence one value for the process.
volatile std::sig_atomic_t requested = 0;

void record_stop(int signal) {
  requested = signal;
}

}  // namespace

void catch_stop_signals() {
  struct sigaction action {};
  action.sa_handler = record_stop;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write or fsync of the outputs the signal lands in goes on, not fails.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  for (const int signal : {SIGTERM, SIGINT, SIGHUP}) sigaction(signal, &action, nullptr);
}

int stop_signal() {
  return requested;
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGHUP:
      return "SIGHUP";
    default:
      return fmt::format("signal {}", signal);
  }
}

}  // namespace onion::sim
