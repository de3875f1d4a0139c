#include "servoscope/base/time.hpp"

#include "servoscope/base/units.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace servoscope {

double Timescale::seconds(Tick t) const {
  Femtos fs;
  if (!__builtin_mul_overflow(t, fs_per_tick, &fs)) return static_cast<double>(fs) / 1e15;
  return static_cast<double>(static_cast<long double>(t) * static_cast<long double>(fs_per_tick) / 1e15L);
}

Tick Timescale::floor_ticks(Femtos d) const {
  Tick q = d / fs_per_tick;
  if (d % fs_per_tick != 0 && d < 0) --q;
  return q;
}

Tick Timescale::floor_ticks_of_ps(Tick ps) const {
  const __int128 fs = static_cast<__int128>(ps) * 1000;
  __int128 q = fs / fs_per_tick;
  if (fs % fs_per_tick != 0 && fs < 0) --q;
  return static_cast<Tick>(q);
}

Tick Timescale::ceil_ticks(Femtos d) const {
  Tick q = d / fs_per_tick;
  if (d % fs_per_tick != 0 && d > 0) ++q;
  return q;
}

std::string Timescale::to_string() const {
  static constexpr std::array<std::pair<Femtos, const char*>, 6> units{{
      {1'000'000'000'000'000, "s"}, {1'000'000'000'000, "ms"}, {1'000'000'000, "us"},
      {1'000'000, "ns"}, {1'000, "ps"}, {1, "fs"}}};
  for (auto [fs, name] : units)
    if (fs_per_tick % fs == 0) return fmt::format("{} {}", fs_per_tick / fs, name);
  return fmt::format("{} fs", fs_per_tick);
}

std::optional<Timescale> parse_timescale(std::string_view magnitude, std::string_view unit) {
  Femtos m = 0;
  if (magnitude == "1") m = 1;
  else if (magnitude == "10") m = 10;
  else if (magnitude == "100") m = 100;
  else return std::nullopt;
  // IEEE 1364 names six units; the table knows more spellings than a VCD may use
  if (unit != "s" && unit != "ms" && unit != "us" && unit != "ns" && unit != "ps" && unit != "fs") return std::nullopt;
  const auto per_unit = time_unit_femtos(unit);
  if (!per_unit) return std::nullopt;
  const Femtos u = *per_unit;
  return Timescale{m * u};
}

Femtos femtos_from_seconds(double s) {
  // callers check their input's range and say so; beyond ±9223 s (or NaN)
  // this saturates rather than leave std::llround undefined
  const double fs = s * 1e15;
  if (!(std::fabs(fs) < 9.2e18)) return std::isnan(fs) ? 0 : fs < 0 ? -INT64_MAX : INT64_MAX;
  return static_cast<Femtos>(std::llround(fs));
}

namespace {
struct Unit { double scale; const char* name; };

Unit pick_unit(double s) {
  double a = std::fabs(s);
  if (a >= 1.0 || a == 0.0) return {1.0, "s"};
  if (a >= 1e-3) return {1e3, "ms"};
  if (a >= 1e-6) return {1e6, "µs"};
  return {1e9, "ns"};
}

std::string trimmed(double v, int min_decimals, int max_decimals) {
  std::string s = fmt::format("{:.{}f}", v, max_decimals);
  auto dot = s.find('.');
  if (dot == std::string::npos) return s;
  std::size_t keep = dot + 1 + static_cast<std::size_t>(min_decimals);
  while (s.size() > keep && s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

int decimals_for(double resolution_in_unit, int min_decimals) {
  if (!(resolution_in_unit > 0)) return min_decimals;
  int d = static_cast<int>(std::ceil(-std::log10(resolution_in_unit) - 1e-9));
  return std::clamp(d, min_decimals, 12);
}

constexpr double kClockFrom = 3600;  // from an hour on, h:mm:ss

// a double's seconds in femtoseconds, past the 9223 s that 64 bits hold
__int128 femtos_wide(double seconds) {
  seconds = std::clamp(seconds, -1e15, 1e15);  // 31 million years: beyond every capture
  const double whole = std::floor(seconds);
  return static_cast<__int128>(static_cast<std::int64_t>(whole)) * 1'000'000'000'000'000 +
         std::llround((seconds - whole) * 1e15);
}
}  // namespace

std::string format_clock(__int128 fs, int decimals) {
  decimals = std::clamp(decimals, 0, 15);
  std::string out;
  if (fs < 0) {
    out.push_back('-');
    fs = -fs;
  }
  __int128 unit = 1;
  for (int i = decimals; i < 15; ++i) unit *= 10;
  fs = (fs + unit / 2) / unit;  // in units of 10^-decimals s, rounded half up
  __int128 per_second = 1;
  for (int i = 0; i < decimals; ++i) per_second *= 10;
  const auto frac = static_cast<std::uint64_t>(fs % per_second);
  auto secs = static_cast<std::uint64_t>(fs / per_second);
  const std::uint64_t days = secs / 86400, h = secs / 3600 % 24, m = secs / 60 % 60, s = secs % 60;
  if (days) out += fmt::format("{}d {:02}:{:02}:{:02}", days, h, m, s);
  else out += fmt::format("{}:{:02}:{:02}", h, m, s);
  if (decimals) out += fmt::format(".{:0{}}", frac, decimals);
  return out;
}

namespace {
std::string clock_duration(double seconds, double resolution_s, int min_decimals) {
  // the digits a duration in seconds would have, on the clock's seconds
  return format_clock(femtos_wide(seconds), decimals_for(resolution_s, min_decimals));
}
}  // namespace

std::string format_duration(double seconds, double resolution_s, int min_decimals) {
  if (std::isfinite(seconds) && std::fabs(seconds) >= kClockFrom) return clock_duration(seconds, resolution_s, min_decimals);
  Unit u = pick_unit(seconds);
  int d = decimals_for(resolution_s * u.scale, min_decimals);
  return trimmed(seconds * u.scale, min_decimals, d) + " " + u.name;
}

std::string format_instant(double seconds, double resolution_s) {
  // fixed digits, so that columns of time stamps line up
  if (std::isfinite(seconds) && std::fabs(seconds) >= kClockFrom) return format_clock(femtos_wide(seconds), decimals_for(resolution_s, 6));
  return fmt::format("{:.{}f} s", seconds, decimals_for(resolution_s, 6));
}

std::string format_instant(Tick t, Timescale ts, double resolution_s) {
  const __int128 fs = static_cast<__int128>(t) * ts.fs_per_tick;
  // under an hour a double holds every digit shown (3600 s in ps is below 2^53)
  if ((fs < 0 ? -fs : fs) < static_cast<__int128>(kClockFrom) * 1'000'000'000'000'000)
    return format_instant(ts.seconds(t), resolution_s);
  return format_clock(fs, decimals_for(resolution_s, 6));
}

std::string format_frequency(double hz) {
  if (!std::isfinite(hz)) return "-";
  if (hz >= 1e6) return fmt::format("{:.7g} MHz", hz / 1e6);
  if (hz >= 1e3) return fmt::format("{:.7g} kHz", hz / 1e3);
  return fmt::format("{:.7g} Hz", hz);
}

}  // namespace servoscope
