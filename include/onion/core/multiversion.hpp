#pragma once
// ONION_MULTIVERSION marks the hot loops of the step (hydro, timestep, interior mass,
// invariants). On x86-64 Linux each is compiled twice, for the x86-64 baseline (SSE2) and for
// AVX2, and the dynamic loader picks one at start-up (GNU ifunc): the build stays portable,
// without -march=native, yet a machine with AVX2 runs 4-wide vectors, which halves the cost of
// the divisions that bound these loops. AVX2 does not include FMA, so no multiply-add is
// contracted and both clones round every operation the same way: a run gives the same bits on
// every machine. Elsewhere, or with -DONION_NO_MULTIVERSION (baseline code only, e.g. to
// check that both clones give the same bits), the macro is empty.
#if defined(__x86_64__) && defined(__linux__) && defined(__has_attribute) && \
    !defined(ONION_NO_MULTIVERSION)
#if __has_attribute(target_clones)
#define ONION_MULTIVERSION [[gnu::target_clones("avx2", "default")]]
// For code that needs a different body per instruction set and dispatches by hand
// (hydro/timestep.cpp): the AVX2 variant, selected when __builtin_cpu_supports("avx2").
#define ONION_MULTIVERSION_X86 1
#define ONION_TARGET_AVX2 [[gnu::target("avx2")]]
#endif
#endif
#ifndef ONION_MULTIVERSION
#define ONION_MULTIVERSION
#endif
