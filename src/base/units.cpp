#include "servoscope/base/units.hpp"
#include "servoscope/base/text.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

#include "servoscope/base/decimal.hpp"

namespace servoscope {
namespace {

std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Where the number ends and the unit begins: after the last character a
// decimal can hold.
std::size_t number_end(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == '+' || s[i] == '-' ||
                          ((s[i] == 'e' || s[i] == 'E') && i + 1 < s.size() &&
                           (std::isdigit(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '-' || s[i + 1] == '+'))))
    ++i;
  return i;
}

}  // namespace

std::optional<Femtos> time_unit_femtos(std::string_view unit) {
  unit = trim_blanks(unit);
  // µ written as U+00B5 (micro sign) or U+03BC (Greek mu): both are "u"
  for (std::string_view micro : {"\xC2\xB5", "\xCE\xBC"})
    if (unit.starts_with(micro)) {
      std::string_view rest = unit.substr(micro.size());
      return iequals(rest, "s") ? std::optional<Femtos>(1'000'000'000) : std::nullopt;
    }
  if (iequals(unit, "s") || iequals(unit, "sec") || iequals(unit, "secs") || iequals(unit, "second") ||
      iequals(unit, "seconds"))
    return 1'000'000'000'000'000;
  if (iequals(unit, "ms") || iequals(unit, "msec")) return 1'000'000'000'000;
  if (iequals(unit, "us") || iequals(unit, "usec")) return 1'000'000'000;
  if (iequals(unit, "ns") || iequals(unit, "nsec")) return 1'000'000;
  if (iequals(unit, "ps") || iequals(unit, "psec")) return 1'000;
  if (iequals(unit, "fs") || iequals(unit, "fsec")) return 1;
  if (iequals(unit, "min")) return 60'000'000'000'000'000;
  return std::nullopt;
}

namespace {
// A decimal and a time unit (seconds when none and `unit_needed` is false).
// In femtoseconds, or (`picos`) in picoseconds as picos_of floors them.
std::optional<std::int64_t> decimal_with_unit(std::string_view text, bool negative_ok, bool unit_needed,
                                              bool picos = false) {
  text = trim_blanks(text);
  const std::size_t cut = number_end(text);
  Decimal d;
  if (!parse_decimal(text.substr(0, cut), '.', d) || (!negative_ok && d.negative && d.mantissa != 0)) return std::nullopt;
  const std::string_view unit = trim_blanks(text.substr(cut));
  if (unit.empty() && unit_needed) return std::nullopt;
  const auto per_unit = unit.empty() ? std::optional<Femtos>(1'000'000'000'000'000) : time_unit_femtos(unit);
  if (!per_unit) return std::nullopt;
  // the unit as m × 10^k fs (a minute is 6 × 10^16): the decimal × 10^k
  // exactly, then × m with the overflow checked
  int k = 0;
  Femtos m = *per_unit;
  for (; m % 10 == 0; m /= 10) ++k;
  std::int64_t out = 0;
  if (!(picos ? picos_of(d, k - 15, out) : femtos_of(d, k - 15, out)) || __builtin_mul_overflow(out, m, &out))
    return std::nullopt;
  return out;
}
}  // namespace

std::optional<Femtos> parse_duration(std::string_view text) { return decimal_with_unit(text, false, false); }

std::optional<Femtos> parse_time_with_unit(std::string_view text) { return decimal_with_unit(text, true, true); }
std::optional<Tick> parse_time_with_unit_ps(std::string_view text) { return decimal_with_unit(text, true, true, true); }

std::optional<double> parse_frequency(std::string_view text) {
  text = trim_blanks(text);
  const std::size_t cut = number_end(text);
  double v = 0;
  if (!parse_number(text.substr(0, cut), false, v) || !std::isfinite(v) || !(v > 0)) return std::nullopt;
  const std::string_view unit = trim_blanks(text.substr(cut));
  if (unit.empty() || unit == "Hz") return v;
  if (unit == "kHz") return v * 1e3;
  if (unit == "MHz") return v * 1e6;
  if (unit == "GHz") return v * 1e9;
  return std::nullopt;
}

}  // namespace servoscope
