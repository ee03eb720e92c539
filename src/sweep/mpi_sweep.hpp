#pragma once
// `mpirun -n N onion sweep FILE --mpi`: the sweep of run_sweep over the ranks of an MPI job.
// Part of the command-line program only, so that the library and the Python module do not
// depend on MPI.
#include <functional>
#include <string>
#include <vector>

#include "onion/sweep/sweep.hpp"

namespace onion::sweep {

// Runs one task in this process and returns its exit code: `argv` is the `onion run` command
// line a local sweep would start (argv[0] "onion"), from the folder the task runs in.
using RunInProcess = std::function<int(const std::vector<std::string>& argv)>;

// Runs a command, reports what it throws as the command line reports errors (one line on
// stderr) and returns its exit code.
using Guard = std::function<int(const std::function<int()>& command)>;

// Called on every rank. Rank 0 runs the sweep as run_sweep does (what to run or keep, results.csv,
// progress lines, exit code), under `guard`, handing its tasks out one at a time to whichever
// other rank is free; those ranks run each with `run`, its stdout and stderr appended to the
// run's stderr.txt as a local sweep's child's are. Every rank returns rank 0's exit code.
// Throws InputError for a job of one rank.
int run_sweep_mpi(const SweepCommand& command, const RunInProcess& run, const Guard& guard);

}  // namespace onion::sweep
