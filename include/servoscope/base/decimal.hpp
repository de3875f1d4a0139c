// Numbers as instruments and users write them, kept exact: a decimal is its
// digits and a power of ten, so a time stamp of 0.000123456789 s becomes an
// exact count of femtoseconds, and a double only when one correctly rounded
// operation makes it. The one decimal parser of servoscope: the CSV readers'
// general and hot paths, durations and the spec all come through here.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <string_view>

#include "servoscope/base/time.hpp"

namespace servoscope {

// ±mantissa × 10^exp10, with up to 19 significant digits kept (digits beyond
// those only move the exponent).
struct Decimal {
  std::uint64_t mantissa = 0;
  int exp10 = 0;
  bool negative = false;
};

// [+-]digits[point digits][(e|E)[+-]digits]; false when `s` is anything else
// (blanks, "nan", "inf", hex).
bool parse_decimal(std::string_view s, char point, Decimal& d);
// An exponent part, if any, added to d.exp10; the rest must be empty.
bool parse_exponent(const char* p, const char* e, Decimal& d);

namespace detail {
inline constexpr std::int64_t kPow10[19] = {1,
                                            10,
                                            100,
                                            1000,
                                            10000,
                                            100000,
                                            1000000,
                                            10000000,
                                            100000000,
                                            1000000000,
                                            10000000000,
                                            100000000000,
                                            1000000000000,
                                            10000000000000,
                                            100000000000000,
                                            1000000000000000,
                                            10000000000000000,
                                            100000000000000000,
                                            1000000000000000000};

// m × 10^e (e < 0: rounded half up), false when it does not fit 64 bits
inline bool scaled(std::int64_t m, int e, std::int64_t& v) {
  if (e >= 0) return e <= 18 && !__builtin_mul_overflow(m, kPow10[e], &v);
  if (-e > 18) {
    v = 0;
  } else {
    const std::int64_t q = kPow10[-e];
    v = m / q;
    if ((m % q) * 2 >= q) ++v;  // round half up
  }
  return true;
}
}  // namespace detail

// The decimal × 10^scale_exp10 seconds in femtoseconds, exactly (rounded half
// up below a femtosecond); false when it does not fit 64 bits (±9223 s).
// Inline: the CSV hot path calls it for every row.
inline bool femtos_of(const Decimal& d, double scale_exp10, Femtos& out) {
  if (d.mantissa > static_cast<std::uint64_t>(INT64_MAX)) return false;
  std::int64_t v;
  if (!detail::scaled(static_cast<std::int64_t>(d.mantissa), d.exp10 + 15 + static_cast<int>(scale_exp10), v))
    return false;
  out = d.negative ? -v : v;
  return true;
}

// The same instant in picoseconds, the CSV readers' ticks: the femtoseconds
// femtos_of gives, floored to a picosecond, so that both agree wherever
// femtoseconds fit; false beyond 64 bits of picoseconds (±106 days).
inline bool picos_of(const Decimal& d, double scale_exp10, Tick& out) {
  if (d.mantissa > static_cast<std::uint64_t>(INT64_MAX)) return false;
  const auto m = static_cast<std::int64_t>(d.mantissa);
  const int e = d.exp10 + 12 + static_cast<int>(scale_exp10);  // value × 10^e ps
  std::int64_t v;
  if (e >= 0) {  // whole picoseconds: nothing to round
    if (!detail::scaled(m, e, v)) return false;
    out = d.negative ? -v : v;
    return true;
  }
  // digits below a picosecond: rounded to a femtosecond, then floored
  if (e + 3 >= 0) {
    const __int128 fs = static_cast<__int128>(m) * detail::kPow10[e + 3] * (d.negative ? -1 : 1);
    out = static_cast<Tick>(fs >= 0 ? fs / 1000 : -((-fs + 999) / 1000));
    return true;
  }
  detail::scaled(m, e + 3, v);
  if (d.negative) v = -v;
  out = v >= 0 ? v / 1000 : -((-v + 999) / 1000);
  return true;
}

// a − b, exactly; false when the exponents lie too far apart or the
// difference needs more than 64 bits of mantissa.
bool decimal_difference(const Decimal& a, const Decimal& b, Decimal& out);

// The decimal as a double in one correctly rounded operation, when exact
// inputs allow it (mantissa below 2^53, |exponent| ≤ 22); else false, and
// the caller takes the slow, general conversion.
inline bool decimal_to_double(const Decimal& d, double& out) {
  static constexpr double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                     1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (d.mantissa >= (1ull << 53) || d.exp10 < -22 || d.exp10 > 22) return false;
  const double m = static_cast<double>(d.mantissa);
  out = d.exp10 >= 0 ? m * p10[d.exp10] : m / p10[-d.exp10];
  if (d.negative) out = -out;
  return true;
}

// A number as instruments write it — leading '+', engineering exponents, a
// decimal comma when asked — as a double; false when the field is not one.
bool parse_number(std::string_view s, bool decimal_comma, double& out);

}  // namespace servoscope
