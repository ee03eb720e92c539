#pragma once
// What every benchmark program shares: its command line (a time budget per measurement and a
// number of repetitions, the best of which is reported) and the description of the build
// printed with its figures, so that they can be reproduced.
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <optional>

#include "onion/core/multiversion.hpp"
#include "onion/io/json.hpp"
#include "onion_bench_config.hpp"

namespace onion::bench {

struct Budget {
  double seconds;   // per measurement
  int repetitions;  // the best one is reported
};

// `program [seconds [repetitions]]`; prints the usage and returns nothing on bad arguments.
inline std::optional<Budget> parse_budget(int argc, char** argv, double default_seconds,
                                          const char* usage) {
  const Budget b{argc > 1 ? std::atof(argv[1]) : default_seconds,
                 argc > 2 ? std::atoi(argv[2]) : 5};
  if (!(b.seconds > 0.0) || b.repetitions < 1) {
    std::cerr << "usage: " << usage << "\n";
    return std::nullopt;
  }
  return b;
}

// The calling thread's CPU seconds: on a shared machine the wall clock also counts the time
// other processes hold the core, which made repeated measurements differ by a factor 1.5-2.
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

inline nlohmann::ordered_json build_info() {
  nlohmann::ordered_json build;
  build["build_type"] = build_type;
  build["compiler"] = cxx_compiler;
  build["CMAKE_CXX_FLAGS"] = cxx_flags;
  build[cxx_flags_config_name] = cxx_flags_config;
  // Which variant of the hot loops this machine runs (core/multiversion.hpp).
#if defined(ONION_MULTIVERSION_X86)
  build["hot_loops"] = __builtin_cpu_supports("avx2") ? "avx2" : "baseline";
#else
  build["hot_loops"] = "baseline (no multiversioning)";
#endif
  return build;
}

// What every benchmark prints ahead of its figures: what it measures, its budget (the seconds
// go under `seconds_key`, after what they are spent on) and the build.
inline nlohmann::ordered_json report_head(const char* benchmark, const char* description,
                                          const char* seconds_key, const Budget& budget) {
  nlohmann::ordered_json out;
  out["benchmark"] = benchmark;
  out["description"] = description;
  out[seconds_key] = budget.seconds;
  out["repetitions"] = budget.repetitions;
  out["build"] = build_info();
  return out;
}

}  // namespace onion::bench
