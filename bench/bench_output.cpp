// The cost of a run's output (io/run_output.hpp), as Simulation pays it, on one core:
//
//   for N = 300, 1000 and 10000 zones: microseconds per snapshot (11 gas fields of N values
//   and the shells, as a gas run writes them, the index rewrites that fall to it included,
//   with a history row every 10 steps and 10 steps per snapshot), the same for the first
//   100 and the last 100 of 1000 snapshots (output that grew with the run would show here),
//   and the seconds finish() takes to make run.h5 self-contained.
//
//   bench_output [seconds_per_repetition [repetitions]]
//
// Files go to $TMPDIR (default /tmp), so the figures include the file system's write and
// fsync. Best of the repetitions. Prints JSON on stdout.
#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench_common.hpp"
#include "onion/io/json.hpp"
#include "onion/io/run_output.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace onion;
namespace fs = std::filesystem;

constexpr int snapshots = 1000;
constexpr int rows_per_snapshot = 10;
constexpr std::size_t history_columns = 20;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Costs {
  double per_snapshot_us = 0.0;
  double first_100_us = 0.0;
  double last_100_us = 0.0;
  double finish_s = 0.0;
};

Costs one_run(const fs::path& dir, std::size_t zones) {
  const std::vector<double> edge(zones + 1, 1.0), zone(zones, 2.0);
  std::vector<Field> gas;
  for (const char* name : {"r", "v", "m"}) gas.push_back({name, edge, {"code length", "", 1.0}});
  for (const char* name : {"dm", "rho", "u", "p", "q", "T", "id", "x"})
    gas.push_back({name, zone, {"code density", "", 1.0}});
  const std::vector<Field> shells = {{"m", zone, {"code mass", "", 1.0}},
                                     {"t_shock", zone, {"code time", "", 1.0}}};
  std::vector<std::pair<std::string, UnitOf>> columns;
  for (std::size_t c = 0; c < history_columns; ++c)
    columns.emplace_back(fmt::format("c{}", c), UnitOf{"code", "", 1.0});
  const std::vector<double> row(history_columns, 1.0);

  Costs costs;
  RunOutput out(dir, "[run]\n", "bench");
  out.declare_history(columns);
  const auto start = Clock::now();
  auto last = start;
  for (int k = 0; k < snapshots; ++k) {
    for (int r = 0; r < rows_per_snapshot; ++r) out.append_history(row);
    out.write_shells(shells);
    out.write_snapshot(k, std::nullopt, {{"gas", gas}});
    if (k == 99) costs.first_100_us = seconds_since(start) * 1e6 / 100;
    if (k == snapshots - 101) last = Clock::now();
  }
  costs.last_100_us = seconds_since(last) * 1e6 / 100;
  costs.per_snapshot_us = seconds_since(start) * 1e6 / snapshots;
  const auto t_finish = Clock::now();
  out.finish();
  costs.finish_s = seconds_since(t_finish);
  return costs;
}

}  // namespace

int main(int argc, char** argv) {
  const auto budget =
      bench::parse_budget(argc, argv, 1.0, "bench_output [seconds_per_repetition [repetitions]]");
  if (!budget) return 2;
  const char* tmp = std::getenv("TMPDIR");
  const fs::path dir =
      fs::path(tmp ? tmp : "/tmp") / fmt::format("onion-bench-output-{}", ::getpid());
  nlohmann::ordered_json report =
      bench::report_head("bench_output", "microseconds per snapshot of a gas run, 1000 snapshots",
                         "seconds_per_repetition", *budget);
  for (const std::size_t zones : {std::size_t{300}, std::size_t{1000}, std::size_t{10000}}) {
    Costs best;
    best.per_snapshot_us = 1e300;
    const auto t0 = Clock::now();
    for (int rep = 0; rep < budget->repetitions || seconds_since(t0) < budget->seconds; ++rep) {
      const Costs c = one_run(dir, zones);
      if (c.per_snapshot_us < best.per_snapshot_us) best = c;
      fs::remove_all(dir);
      if (rep + 1 >= budget->repetitions) break;
    }
    nlohmann::ordered_json entry;
    entry["zones"] = zones;
    entry["us_per_snapshot"] = best.per_snapshot_us;
    entry["us_per_snapshot_first_100"] = best.first_100_us;
    entry["us_per_snapshot_last_100"] = best.last_100_us;
    entry["finish_seconds"] = best.finish_s;
    report["runs"].push_back(entry);
  }
  std::cout << report.dump(2) << "\n";
  return 0;
}
