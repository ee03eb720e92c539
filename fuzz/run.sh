#!/bin/sh
# Builds the fuzz targets with clang (address + undefined sanitizers, libFuzzer) in BUILD_DIR
# and runs each for SECONDS over a seed corpus of the project's own input and table files.
# usage: fuzz/run.sh BUILD_DIR SECONDS
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=$1
seconds=$2
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DONION_FUZZ=ON \
  -DONION_BUILD_TESTS=OFF -DONION_BUILD_BENCH=OFF -DONION_WERROR=OFF >/dev/null
cmake --build "$build" --target fuzz_input_file fuzz_profile_table
for target in fuzz_input_file fuzz_profile_table; do
  corpus="$build/corpus/$target"
  mkdir -p "$corpus"
  case $target in
    fuzz_input_file) find "$src/examples" "$src/validation" "$src/tests/regression" -name '*.toml' \
                       -exec cp {} "$corpus/" \; ;;
    fuzz_profile_table) find "$src/tests/regression" -name '*.txt' -exec cp {} "$corpus/" \; ;;
  esac
  echo "fuzzing $target for $seconds s"
  "$build/fuzz/$target" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    -print_final_stats=1 "$corpus"
done
