#pragma once
// exp and log inlined into the table lookups, which are otherwise bound by the latency of two
// libm calls. Both are the table-driven reductions of Tang (1989, ACM TOMS 15, 144; 1990, 16,
// 378): a 64-entry table and a short polynomial, within a few ulp of std::exp and std::log
// over the ranges the tables use (tests/test_cooling_table.cpp checks). Below them, log2_poly
// and exp2_poly, less accurate and vectorisable, for the lookups with a UV background. Private
// to src/cooling.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace onion::cooling::detail {

inline constexpr int table_bits = 6;
inline constexpr int table_size = 1 << table_bits;

struct FastMathTables {
  std::array<double, table_size> exp2_j;  // 2^(j / 64)
  std::array<double, table_size> inv_c;   // 1 / c_j, c_j = 1 + (j + 0.5) / 64
  std::array<double, table_size> ln_c;    // ln c_j
  FastMathTables() {
    for (int j = 0; j < table_size; ++j) {
      const auto i = static_cast<std::size_t>(j);
      exp2_j[i] = std::exp2(static_cast<double>(j) / table_size);
      const double c = 1.0 + (static_cast<double>(j) + 0.5) / table_size;
      inv_c[i] = 1.0 / c;
      ln_c[i] = std::log(c);
    }
  }
};
inline const FastMathTables fast_math_tables;

// e^x for x in [-708, 709] (clamped there: the tables never leave [-691, 0]).
// x = (64 k + j) ln2 / 64 + r, |r| <= ln2 / 128: e^x = 2^k 2^(j/64) e^r, e^r to r^5 / 120.
inline double fast_exp(double x) {
  constexpr double n_over_ln2 = table_size * 1.4426950408889634;
  constexpr double ln2_hi = 6.93147180369123816490e-01 / table_size;  // ln2 / 64, split
  constexpr double ln2_lo = 1.90821492927058770002e-10 / table_size;
  constexpr double shifter = 6755399441055744.0;  // 1.5 2^52: adding it rounds to an integer
  x = x < -708.0 ? -708.0 : (x > 709.0 ? 709.0 : x);
  const double shifted = x * n_over_ln2 + shifter;
  const double nd = shifted - shifter;
  // n = nd as an integer, read from the low bits of `shifted` (|n| < 2^51) rather than
  // converted: the same value, in operations that vectorise (AVX2 has no double -> int64).
  const std::int64_t n =
      std::bit_cast<std::int64_t>(shifted) - std::bit_cast<std::int64_t>(shifter);
  const double r = (x - nd * ln2_hi) - nd * ln2_lo;
  const double r2 = r * r;
  const double p =
      1.0 + r + r2 * (0.5 + r * (1.0 / 6.0)) + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
  const auto j = static_cast<std::size_t>(n & (table_size - 1));
  const std::int64_t k = n >> table_bits;  // floor(n / 64): (n - j) / 64
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
  return fast_math_tables.exp2_j[j] * p * scale;
}

// ln x for finite normal x > 0. x = 2^e m, m in [1, 2), m in the 1/64-wide cell about c_j:
// ln x = e ln2 + ln c_j + ln(1 + f), f = m / c_j - 1, |f| < 1/128.
inline double fast_log_normal(double x) {
  constexpr double ln2 = 6.93147180559945309417e-01;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
  const auto j = static_cast<std::size_t>((bits >> (52 - table_bits)) & (table_size - 1));
  const double f = m * fast_math_tables.inv_c[j] - 1.0;
  const double f2 = f * f;
  // ln(1 + f) to f^7 / 7: |f|^8 / 8 < 2e-18.
  const double lnf = f - f2 * (0.5 - f * (1.0 / 3.0)) -
                     f2 * f2 * (0.25 - f * (1.0 / 5.0) + f2 * (1.0 / 6.0 - f * (1.0 / 7.0)));
  // e + 1023 as a double, exactly, from 2^52 + (e + 1023) (AVX2 has no int64 -> double).
  const double biased = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ull) - 0x1p52;
  return (biased - 1023.0) * ln2 + (fast_math_tables.ln_c[j] + lnf);
}

// ln x for finite x > 0 (subnormals through std::log).
inline double fast_log(double x) {
  if (x < 0x1p-1022) [[unlikely]]
    return std::log(x);
  return fast_log_normal(x);
}

// log2 and 2^x for the lookups of a table with a UV background (two logarithms, two
// exponentials per zone), as polynomials alone: no table, no branch, only the integer and
// floating operations SSE2 has on packed doubles, so that the batch's stages vectorise (two
// zones per instruction; four in the AVX2 clone). Less accurate than fast_log and fast_exp,
// and enough: their errors shift the lookup by <= 1.1e-10 in ln u and ln n_H and scale the
// rates by <= 4e-11, against the table's own error of ~1e-4. The coefficients are minimax (Remez)
// fits printed by tools/fit_fast_math.py, of odd degree so that the error has the same sign at
// both ends of the reduced interval: each function is continuous (to rounding) where its
// reduction switches. The polynomials go in Estrin's scheme (a dependency chain of four
// multiply-adds, not eleven) for the single calls, which wait on them.

// Both as templates over T, a double or a GCC vector of two (Pair2): a single lookup takes
// log2 of u and n_H, and 2^x of Lambda and Gamma, side by side in one SSE register, half the
// instructions of two scalar calls; lane by lane the same operations, so the same bits.
typedef double Pair2 __attribute__((vector_size(2 * sizeof(double))));
typedef std::uint64_t Pair2Bits __attribute__((vector_size(2 * sizeof(std::uint64_t))));
template <class T>
struct BitsOf {
  using type = std::uint64_t;
};
template <>
struct BitsOf<Pair2> {
  using type = Pair2Bits;
};

// log2 x for x > 0 (x below 2^-1022, a subnormal, counts as 2^-1022). x = 2^k m with m in
// [sqrt(1/2), sqrt(2)) (the reduction of musl's log2): log2 x = k + p(m - 1), p the degree-11
// fit of log2(1 + f), absolute error 1.6e-10. Degree 11 rather than 9 (6.5e-9), at about the
// same latency, for the derivative: d/du is the interpolant's slope times 1 / u, and the
// error's own slope makes that differ from the slope of the rate as computed, by up to 5.9e-6
// of (Lambda + Gamma) / u at degree 9, 1.7e-7 at 11 (measured, tests/test_cooling_table.cpp).
template <class T>
inline T log2_poly(T x) {
  using U = typename BitsOf<T>::type;
  constexpr std::uint64_t sqrt_half = 0x3FE6A09E667F3BCDull;          // bits of sqrt(1/2)
  constexpr std::uint64_t shift = 0x3FF0000000000000ull - sqrt_half;  // bits of 1 minus those
  constexpr std::uint64_t two52 = 0x4330000000000000ull;              // bits of 2^52
  const T tiny = T{} + 0x1p-1022;
  x = x < tiny ? tiny : x;
  const U bits = std::bit_cast<U>(x) + shift;
  // k + 1023 sits in the exponent field; 2^52 + (k + 1023) - (2^52 + 1023) converts it
  // exactly without the int64 -> double instruction SSE2 and AVX2 lack.
  const T k = std::bit_cast<T>((bits >> 52) | two52) - (0x1p52 + 1023.0);
  const T f = std::bit_cast<T>((bits & 0x000FFFFFFFFFFFFFull) + sqrt_half) - 1.0;
  const T f2 = f * f, f4 = f2 * f2, f8 = f4 * f4;
  const T p01 = -0x1.f9fed82390472p-36 + 0x1.7154766a16f5cp+0 * f;
  const T p23 = -0x1.715475cd7d58fp-1 + 0x1.ec705561c9946p-2 * f;
  const T p45 = -0x1.7154a63678533p-2 + 0x1.2786aac9d4cfep-2 * f;
  const T p67 = -0x1.ec7f39cc91fc7p-3 + 0x1.a33cfa165ae50p-3 * f;
  const T p89 = -0x1.6daa8c0ebd94bp-3 + 0x1.63c9b6984115dp-3 * f;
  const T p1011 = -0x1.5f789e54b9657p-3 + 0x1.8c9bab70fddcfp-4 * f;
  return k + (((p01 + p23 * f2) + (p45 + p67 * f2) * f4) + (p89 + p1011 * f2) * f8);
}

// 2^y, y clamped to [-1021, 1023] (the result stays normal). y = n + f, n = round(y), f in
// [-1/2, 1/2]: 2^y = 2^n q(f), q the degree-7 fit of 2^f, relative error 4.0e-11; 2^n is
// added into the exponent field of q(f).
template <class T>
inline T exp2_poly(T y) {
  using U = typename BitsOf<T>::type;
  constexpr double shifter = 0x1.8p52;  // y + 1.5 2^52 rounds y to an integer, in the low bits
  const T lo = T{} - 1021.0, hi = T{} + 1023.0;
  y = y < lo ? lo : (y > hi ? hi : y);
  const T shifted = y + shifter;
  const T f = y - (shifted - shifter);
  const T f2 = f * f, f4 = f2 * f2;
  const T q01 = 0x1.ffffffffabbcep-1 + 0x1.62e42ff116292p-1 * f;
  const T q23 = 0x1.ebfbe0a4be7eap-3 + 0x1.c6b08aaf2dee4p-5 * f;
  const T q45 = 0x1.3b29dc40d8379p-7 + 0x1.5d8a70894866fp-10 * f;
  const T q67 = 0x1.446a1fd9b749fp-13 + 0x1.fe1782c4fcac5p-17 * f;
  const T q = (q01 + q23 * f2) + (q45 + q67 * f2) * f4;
  // The low bits of `shifted` hold n (two's complement); shifted left by 52 they are n in the
  // exponent field.
  return std::bit_cast<T>(std::bit_cast<U>(q) + (std::bit_cast<U>(shifted) << 52));
}

}  // namespace onion::cooling::detail
