#pragma once
// exp and log inlined into the table lookups, which are otherwise bound by the latency of two
// libm calls. Both are the table-driven reductions of Tang (1989, ACM TOMS 15, 144; 1990, 16,
// 378): a 64-entry table and a short polynomial, within a few ulp of std::exp and std::log
// over the ranges the tables use (tests/test_cooling_table.cpp checks). Private to src/cooling.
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
  const double nd = (x * n_over_ln2 + shifter) - shifter;
  const auto n = static_cast<std::int64_t>(nd);
  const double r = (x - nd * ln2_hi) - nd * ln2_lo;
  const double r2 = r * r;
  const double p =
      1.0 + r + r2 * (0.5 + r * (1.0 / 6.0)) + r2 * r2 * (1.0 / 24.0 + r * (1.0 / 120.0));
  const auto j = static_cast<std::size_t>(n & (table_size - 1));
  const std::int64_t k = (n - static_cast<std::int64_t>(j)) / table_size;
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
  return fast_math_tables.exp2_j[j] * p * scale;
}

// ln x for finite x > 0 (subnormals through std::log). x = 2^e m, m in [1, 2), m in the
// 1/64-wide cell about c_j: ln x = e ln2 + ln c_j + ln(1 + f), f = m / c_j - 1, |f| < 1/128.
inline double fast_log(double x) {
  constexpr double ln2 = 6.93147180559945309417e-01;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const auto biased = static_cast<std::int64_t>(bits >> 52);
  if (biased == 0) [[unlikely]]
    return std::log(x);
  const double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
  const auto j = static_cast<std::size_t>((bits >> (52 - table_bits)) & (table_size - 1));
  const double f = m * fast_math_tables.inv_c[j] - 1.0;
  const double f2 = f * f;
  // ln(1 + f) to f^7 / 7: |f|^8 / 8 < 2e-18.
  const double lnf = f - f2 * (0.5 - f * (1.0 / 3.0)) -
                     f2 * f2 * (0.25 - f * (1.0 / 5.0) + f2 * (1.0 / 6.0 - f * (1.0 / 7.0)));
  return static_cast<double>(biased - 1023) * ln2 + (fast_math_tables.ln_c[j] + lnf);
}

}  // namespace onion::cooling::detail
