// Internal to the CSV reader: the hot path for the rows that make up nearly
// every large export — `time,value[,…]` with plain decimal or scientific
// numbers. It scans a row once, parsing digits as it finds the separators,
// eight fraction digits at a time (SWAR), and declines (returns nullptr) on
// anything unusual, which the general path then reads or reports.
#pragma once
#include <cstdint>
#include <cstring>

#include "csv_layout.hpp"

namespace servoscope::csv {

// Eight bytes at p: how many of the leading ones are ASCII digits (0..8).
inline unsigned leading_digits8(std::uint64_t v) {
  // a byte is a digit when its high nibble is 3 and adding 6 keeps it 3
  const std::uint64_t hi = v & 0xF0F0F0F0F0F0F0F0ull, hi6 = (v + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull;
  const std::uint64_t bad = (hi ^ 0x3030303030303030ull) | (hi6 ^ 0x3030303030303030ull);
  return bad ? static_cast<unsigned>(__builtin_ctzll(bad)) >> 3 : 8u;
}

// The value of the first n (1..8) digit bytes of v, the first byte most significant.
inline std::uint64_t digits8_value(std::uint64_t v, unsigned n) {
  v <<= 8 * (8 - n);  // the n digits into the low-order places of an 8-digit number
  v = (v & 0x0F0F0F0F0F0F0F0Full) * 2561 >> 8;
  v = (v & 0x00FF00FF00FF00FFull) * 6553601 >> 16;
  return (v & 0x0000FFFF0000FFFFull) * 42949672960001ull >> 32;
}

inline constexpr std::uint64_t kPow10u[9] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};

// A field from p up to the separator or the line's end, parsed as the
// general path parses fields (blanks trimmed, csv::parse_decimal): the end of
// the field, or nullptr. For what the SWAR form below does not take.
[[gnu::cold, gnu::noinline]] inline const char* scan_decimal_field(const char* p, const char* e, char sep, Decimal& d) {
  const char* end = p;
  while (end < e && *end != sep && *end != '\n' && *end != '\r') ++end;
  if (end == e) return nullptr;  // the field may go on in the next chunk
  std::string_view f(p, static_cast<std::size_t>(end - p));
  while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
  while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
  return parse_decimal(f, '.', d) ? end : nullptr;
}

// [+-]digits[.digits][(e|E)±dd] with at most 18 significant digits, the
// digits taken eight at a time (SWAR) and the exponent in one step: the first
// byte after it, or nullptr. Never reads at or past e; anything else (blanks,
// long fractions, odd exponents, the last 24 bytes of a chunk) goes to
// scan_decimal_field.
inline const char* scan_decimal(const char* const start, const char* e, char sep, Decimal& d) {
  const char* p = start;
  if (e - p < 24 || *p == ' ') return scan_decimal_field(start, e, sep, d);
  d.negative = *p == '-';
  p += *p == '-' || *p == '+';
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  const unsigned n1 = leading_digits8(v);
  if (n1 == 8) return scan_decimal_field(start, e, sep, d);
  std::uint64_t m = n1 ? digits8_value(v, n1) : 0;
  p += n1;
  unsigned n2 = 0;
  if (*p == '.') {
    std::memcpy(&v, ++p, 8);
    n2 = leading_digits8(v);
    if (n2 == 8 || n1 + n2 > 18) return scan_decimal_field(start, e, sep, d);
    if (n2) m = m * kPow10u[n2] + digits8_value(v, n2);
    p += n2;
  }
  if (n1 + n2 == 0) return nullptr;
  d.mantissa = m;
  d.exp10 = -static_cast<int>(n2);
  if ((*p | 0x20) == 'e') {
    const unsigned a = static_cast<unsigned>(p[2] - '0'), b = static_cast<unsigned>(p[3] - '0');
    if ((p[1] == '-' || p[1] == '+') && a < 10 && b < 10 && static_cast<unsigned>(p[4] - '0') >= 10) {
      const int x = static_cast<int>(a * 10 + b);
      d.exp10 += p[1] == '-' ? -x : x;
      return p + 4;
    }
    return scan_decimal_field(start, e, sep, d);
  }
  return p;
}

}  // namespace servoscope::csv
