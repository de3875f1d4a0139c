// Time in servoscope is an integer count of ticks of the capture's own
// timescale, so edge times stay exact until a report formats them. Spec limits
// are held in femtoseconds (exact for every limit a datasheet gives) and turned
// into tick thresholds once per file.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace servoscope {

using Tick = std::int64_t;     // a time stamp or duration in capture ticks
using Femtos = std::int64_t;   // a duration in femtoseconds (±9223 s)

struct Timescale {
  Femtos fs_per_tick = 1'000'000;  // 1 ns unless the capture says otherwise

  double tick_seconds() const { return static_cast<double>(fs_per_tick) / 1e15; }
  // Correctly rounded while t × fs_per_tick fits 64 bits (one division of
  // an exact integer), so 2503 ticks of 1 µs print as 0.002503.
  double seconds(Tick t) const;
  // A fractional tick count (a mean, a standard deviation) in seconds.
  double seconds_f(double ticks) const { return ticks * static_cast<double>(fs_per_tick) / 1e15; }
  // Largest tick count not longer than `d`, smallest not shorter than `d`.
  Tick floor_ticks(Femtos d) const;
  Tick ceil_ticks(Femtos d) const;
  // "10 ns", "100 ps", "1 s"
  std::string to_string() const;
};

// Parses a VCD timescale: a magnitude of 1, 10 or 100 and a unit s/ms/us/ns/ps/fs.
std::optional<Timescale> parse_timescale(std::string_view magnitude, std::string_view unit);

// Femtoseconds from a value in seconds, rounded to the nearest femtosecond.
Femtos femtos_from_seconds(double s);
inline double seconds_from_femtos(Femtos f) { return static_cast<double>(f) / 1e15; }

// Human formatting: a duration with a unit picked by magnitude ("2.503 ms",
// "18.0 µs"), at least `min_decimals` and as many more as `resolution_s`
// (the capture's tick) needs, trailing zeros beyond the minimum trimmed.
std::string format_duration(double seconds, double resolution_s, int min_decimals = 3);
// A time stamp in seconds with the digits the resolution needs, at least
// microseconds ("1.900030 s"; "1.90003000 s" on a 10 ns grid).
std::string format_instant(double seconds, double resolution_s);
std::string format_frequency(double hz);

}  // namespace servoscope
