#pragma once
// What every benchmark program shares: its command line (a time budget per measurement and a
// number of repetitions, the best of which is reported) and the description of the build
// printed with its figures, so that they can be reproduced.
#include <cstdlib>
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
  const Budget b{argc > 1 ? std::atof(argv[1]) : default_seconds, argc > 2 ? std::atoi(argv[2]) : 5};
  if (!(b.seconds > 0.0) || b.repetitions < 1) {
    std::cerr << "usage: " << usage << "\n";
    return std::nullopt;
  }
  return b;
}

inline JsonObject build_info() {
  JsonObject build;
  build.set("build_type", build_type);
  build.set("compiler", cxx_compiler);
  build.set("CMAKE_CXX_FLAGS", cxx_flags);
  build.set(cxx_flags_config_name, cxx_flags_config);
  // Which variant of the hot loops this machine runs (core/multiversion.hpp).
#if defined(ONION_MULTIVERSION_X86)
  build.set("hot_loops", __builtin_cpu_supports("avx2") ? "avx2" : "baseline");
#else
  build.set("hot_loops", "baseline (no multiversioning)");
#endif
  return build;
}

}  // namespace onion::bench
