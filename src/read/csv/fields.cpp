// The pieces every CSV dialect's header is made of: fields, numbers, units,
// time column names, sample rates.
#include <cctype>
#include <cmath>
#include <string>

#include "dialect.hpp"
#include "servoscope/base/text.hpp"
#include "servoscope/base/units.hpp"

namespace servoscope::csv {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"')) s.remove_suffix(1);
  return s;
}

void split_into(std::string_view line, char sep, std::vector<std::string_view>& fields,
                std::vector<std::size_t>* starts) {
  fields.clear();
  if (starts) starts->clear();
  for (std::size_t b = 0;;) {
    const auto e = line.find(sep, b);
    if (starts) starts->push_back(b);
    fields.push_back(trim(line.substr(b, e == std::string_view::npos ? e : e - b)));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  split_into(line, sep, out);
  return out;
}

bool is_number(std::string_view s) {
  double v;
  return parse_number(s, false, v);
}

bool number(std::string_view s, double& v) { return parse_number(s, false, v); }


void fail(const std::string& file, std::uint32_t line, const std::string& msg) { throw InputError({file, line, 0}, msg); }

// Seconds per unit of a time or volts per unit of a value: "(ms)", "us",
// "µs" (U+00B5 or U+03BC), "(mV)"...; 0 when unknown.
double unit_scale(std::string_view u, char base) {
  u = trim(u);
  if (u.size() >= 2 && (u.front() == '(' || u.front() == '[')) u = u.substr(1, u.size() - 2);
  u = trim(u);
  // µ (either code point) as u
  std::string s;
  for (std::string_view micro : {"\xC2\xB5", "\xCE\xBC"})
    if (u.starts_with(micro)) {
      s.push_back('u');
      u.remove_prefix(micro.size());
      break;
    }
  s.append(u.data(), u.size());
  if (s.empty()) return 0;
  const char last = static_cast<char>(std::tolower(static_cast<unsigned char>(s.back())));
  const std::string lower = [&] {
    std::string l = s;
    for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  }();
  if (base == 's') {
    const auto fs = time_unit_femtos(s);
    return fs ? static_cast<double>(*fs) / 1e15 : 0;
  }
  if (last != 'v') return 0;
  if (lower == "v" || lower == "volt" || lower == "volts") return 1;
  if (s.size() == 2) {
    switch (s[0]) {
      case 'm': return 1e-3;
      case 'u': return 1e-6;
      case 'k': return 1e3;
      case 'n': return 1e-9;
    }
  }
  return 0;
}

// "time_ms", "Time (us)", "t [s]", "time": seconds per unit, or 0 if not a time name.
double time_name_scale(std::string_view name) {
  std::string l(trim(name));
  for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!(l.starts_with("time") || l == "t" || l.starts_with("t_") || l.starts_with("t ") || l.starts_with("t[") ||
        l.starts_with("t(")))
    return 0;
  auto cut = l.find_first_of("_([ ");
  if (cut == std::string::npos) return l == "time" || l == "t" ? 1 : -1;  // "timestamp": which unit?
  // "time_ms", "Time (us)": the unit after the separator; "time(s)", "t[s]": the bracket is the unit's
  double s = unit_scale(std::string_view(l).substr(l[cut] == '_' || l[cut] == ' ' ? cut + 1 : cut), 's');
  return s > 0 ? s : -1;
}

// "1 MHz", "250 kHz", "24000000" → Hz
double rate_of(std::string_view s) {
  s = trim(s);
  std::size_t n = 0;
  while (n < s.size() && (std::isdigit(static_cast<unsigned char>(s[n])) || s[n] == '.')) ++n;
  double v = 0;
  if (!number(s.substr(0, n), v)) return 0;
  std::string_view u = trim(s.substr(n));
  if (u.starts_with("GHz")) return v * 1e9;
  if (u.starts_with("MHz")) return v * 1e6;
  if (u.starts_with("kHz")) return v * 1e3;
  return v;
}

Femtos samples_to_femtos(double samples, Femtos dt) {
  const double fs = samples * static_cast<double>(dt);
  if (!(std::fabs(fs) < 9.2e18)) return std::isnan(fs) ? 0 : fs < 0 ? -INT64_MAX : INT64_MAX;
  return static_cast<Femtos>(std::llround(fs));
}

}  // namespace servoscope::csv
