#include "servoscope/base/decimal.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <string>

namespace servoscope {
namespace {
// The careful digit loop, for numbers of more than 18 significant digits.
bool parse_decimal_long(const char* p, const char* e, char point, Decimal& d) {
  constexpr std::uint64_t kRoom = 100000000000000000ull;  // 18 digits fit 64 bits with room
  std::uint64_t m = 0;
  int exp = 0;
  bool any = false;
  for (unsigned c; p < e && (c = static_cast<unsigned>(*p - '0')) < 10; ++p, any = true) {
    if (m < kRoom) m = m * 10 + c;
    else ++exp;  // digits beyond what 64 bits hold only move the exponent
  }
  if (p < e && *p == point)
    for (unsigned c; ++p < e && (c = static_cast<unsigned>(*p - '0')) < 10; any = true)
      if (m < kRoom) {
        m = m * 10 + c;
        --exp;
      }
  if (!any) return false;
  d.mantissa = m;
  d.exp10 = exp;
  return parse_exponent(p, e, d);
}
}  // namespace

// An exponent part, if any, added to d.exp10; the rest must be empty.
bool parse_exponent(const char* p, const char* e, Decimal& d) {
  // the usual form, e±dd, in one step
  if (e - p == 4 && (*p == 'e' || *p == 'E') && (p[1] == '-' || p[1] == '+') &&
      static_cast<unsigned>(p[2] - '0') < 10 && static_cast<unsigned>(p[3] - '0') < 10) {
    const int x = (p[2] - '0') * 10 + (p[3] - '0');
    d.exp10 += p[1] == '-' ? -x : x;
    return true;
  }
  if (p < e && (*p == 'e' || *p == 'E')) {
    ++p;
    bool neg = false;
    if (p < e && (*p == '+' || *p == '-')) neg = *p++ == '-';
    if (p == e) return false;
    int x = 0;
    for (; p < e && static_cast<unsigned>(*p - '0') < 10; ++p)
      if (x < 10000) x = x * 10 + (*p - '0');
    d.exp10 += neg ? -x : x;
  }
  return p == e;
}

bool parse_decimal(std::string_view s, char point, Decimal& d) {
  const char* p = s.data();
  const char* const e = p + s.size();
  if (p == e) return false;
  d.negative = false;
  if (*p == '+' || *p == '-') d.negative = *p++ == '-';
  const char* const start = p;
  // the common case, a field of at most 18 digits: no overflow checks needed
  std::uint64_t m = 0;
  unsigned c;
  for (; p < e && (c = static_cast<unsigned>(*p - '0')) < 10; ++p) m = m * 10 + c;
  std::ptrdiff_t digits = p - start, frac = 0;
  if (p < e && *p == point) {
    const char* const f = ++p;
    for (; p < e && (c = static_cast<unsigned>(*p - '0')) < 10; ++p) m = m * 10 + c;
    frac = p - f;
    digits += frac;
  }
  if (digits > 18) return parse_decimal_long(start, e, point, d);
  if (digits == 0) return false;
  d.mantissa = m;
  d.exp10 = -static_cast<int>(frac);
  return parse_exponent(p, e, d);
}

bool parse_number(std::string_view s, bool decimal_comma, double& out) {
  Decimal d;
  // exact mantissa and power of ten: one correctly rounded operation
  if (parse_decimal(s, decimal_comma ? ',' : '.', d) && decimal_to_double(d, out)) return true;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  if (decimal_comma) {
    char buf[64];
    if (s.size() >= sizeof buf) return false;
    std::memcpy(buf, s.data(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      if (buf[i] == ',') buf[i] = '.';
    auto r = std::from_chars(buf, buf + s.size(), out);
    return r.ec == std::errc() && r.ptr == buf + s.size();
  }
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}


bool decimal_difference(const Decimal& a, const Decimal& b, Decimal& out) {
  const int e = std::min(a.exp10, b.exp10);
  if (a.exp10 - e > 18 || b.exp10 - e > 18) return false;
  __int128 p = 1, q = 1;
  for (int k = 0; k < a.exp10 - e; ++k) p *= 10;
  for (int k = 0; k < b.exp10 - e; ++k) q *= 10;
  const __int128 x = static_cast<__int128>(a.mantissa) * p * (a.negative ? -1 : 1);
  const __int128 y = static_cast<__int128>(b.mantissa) * q * (b.negative ? -1 : 1);
  const __int128 d = x - y;
  const __int128 m = d < 0 ? -d : d;
  if (m > static_cast<__int128>(UINT64_MAX)) return false;
  out = Decimal{static_cast<std::uint64_t>(m), e, d < 0};
  return true;
}

}  // namespace servoscope
