#pragma once
#include <string>

// A request to end a run early by SIGTERM, SIGINT or SIGHUP: the handler only records the
// signal; Simulation::run looks at it after each step and ends the run there, with its last
// snapshot, history, checkpoint and summary ("status": "interrupted") written.
namespace onion::sim {

// Installs the handlers. Each is reset to the default after its first signal, so that a second
// Ctrl-C ends a process whose step takes too long at once.
void catch_stop_signals();

// The signal that asked the run to stop, or 0.
[[nodiscard]] int stop_signal();

// "SIGTERM", "SIGINT", "SIGHUP", or "signal N" for another.
[[nodiscard]] std::string signal_name(int signal);

}  // namespace onion::sim
