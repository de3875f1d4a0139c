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
using Femtos = std::int64_t;   // a duration in femtoseconds (±9223 s): a limit, a width, a period

// The latest instant a capture may hold, in its own ticks: 2^62, so that the
// sum of two instants (a rise plus a limit in ticks) still fits 64 bits.
// Instants are never turned into 64-bit femtoseconds (that had capped every
// capture at 9223 s): a report formats them from the ticks in 128 bits. At
// 1 ns (sigrok's and simavr's timescale) that is 146 years; at the CSV
// readers' 1 ps, 53 days; at a VCD's 1 fs, 77 minutes.
inline constexpr Tick kMaxTick = Tick{1} << 62;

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
  // The largest tick count not later than `ps` picoseconds (a log's time).
  Tick floor_ticks_of_ps(Tick ps) const;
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
// microseconds ("1.900030 s"; "1.90003000 s" on a 10 ns grid). From an hour
// on, as a clock reads it: "2:35:00.000000020", "1d 02:13:07.123456789".
std::string format_instant(double seconds, double resolution_s);
// The same, exactly, from a tick count: every digit of a long capture's
// instant (a double holds 1 ps only up to 2.5 h).
std::string format_instant(Tick t, Timescale ts, double resolution_s);
// A whole number of femtoseconds (in 128 bits) as the long form above:
// "[Nd ]H:MM:SS" and `decimals` digits, rounded half up.
std::string format_clock(__int128 fs, int decimals);
std::string format_frequency(double hz);

}  // namespace servoscope
