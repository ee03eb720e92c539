#!/bin/sh
# Builds the fuzz targets with clang (address + undefined sanitizers, libFuzzer) in BUILD_DIR
# and runs each for RUNS inputs over a seed corpus of the project's own input and table files.
# The seed is fixed and the budget is a number of runs, not seconds, so a run explores the same
# inputs on every machine: what passes here passes in CI. Explore further by hand with another
# -seed and more runs, e.g. `fuzz/run.sh build/fuzz 200000 7`.
# usage: fuzz/run.sh BUILD_DIR RUNS [SEED]
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=$1
runs=$2
seed=${3:-1}
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DONION_FUZZ=ON \
  -DONION_BUILD_TESTS=OFF -DONION_BUILD_BENCH=OFF -DONION_WERROR=OFF >/dev/null
cmake --build "$build" --target fuzz_input_file fuzz_profile_table fuzz_uvb_table
for target in fuzz_input_file fuzz_profile_table fuzz_uvb_table; do
  corpus="$build/corpus/$target"
  rm -rf "$corpus"  # a fresh corpus each time: the same seed then explores the same inputs
  mkdir -p "$corpus"
  case $target in
    fuzz_input_file) cp "$src/fuzz/seeds/nested.toml" "$src/fuzz/seeds/overrides.toml" \
                       "$src/fuzz/seeds/sizes.toml" "$corpus/"
                     find "$src/examples" "$src/validation" "$src/tests/regression" -name '*.toml' \
                       -exec cp {} "$corpus/" \; ;;
    fuzz_profile_table) find "$src/tests/regression" -name '*.txt' -exec cp {} "$corpus/" \; ;;
    fuzz_uvb_table) cp "$src/fuzz/seeds/treecool.txt" "$src/fuzz/seeds/spectrum.txt" \
                      "$src/fuzz/seeds/j21.txt" "$corpus/" ;;
  esac
  echo "fuzzing $target: $runs runs, seed $seed"
  "$build/fuzz/$target" -runs="$runs" -seed="$seed" -max_len=4096 -timeout=10 \
    -artifact_prefix="$build/" -print_final_stats=1 "$corpus"
done
