#pragma once
#include "onion/core/state.hpp"
#include "onion/io/checkpoint.hpp"

namespace onion {

// The State's part of a checkpoint. Every array and scalar of State is listed once, in
// checkpoint_state.cpp; a new piece of run state is one more line there (and the round-trip
// test in tests/test_checkpoint.cpp compares every field).
void pack_state(const State& state, Checkpoint& checkpoint);
// Throws InputError if the checkpoint lacks a field.
State unpack_state(const Checkpoint& checkpoint);

}  // namespace onion
