// Units of time and frequency as people write them, and the one duration
// parser: the command line (--min-width 50us), schedules (2s angle=90), the
// CSV readers' column units ("Time (ms)", "(us)") and VCD timescales all
// read their units here, so "µs" (U+00B5), "μs" (U+03BC) and "us" mean the
// same everywhere.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <optional>
#include <string_view>

#include "servoscope/base/time.hpp"

namespace servoscope {

// Femtoseconds per unit: s, ms, us/µs/μs, ns, ps, fs, min, and the spellings
// sec(s), second(s), msec, usec, nsec, psec, fsec; any case. nullopt for
// anything else.
std::optional<Femtos> time_unit_femtos(std::string_view unit);
// The units time_unit_femtos knows, for messages.
inline constexpr std::string_view kTimeUnits = "s, ms, us (µs, usec), ns, ps, fs, min";

// A duration: a non-negative decimal and a time unit, seconds when none
// ("50us", "0.05 ms", "2e-5", "1.5 µs"), exact to the femtosecond. nullopt
// when it is not one, or does not fit (±9223 s).
std::optional<Femtos> parse_duration(std::string_view text);

// An instant that carries its unit, as some exports print their time column
// ("0 ns", "-1.25 us", "20.5ms"): signed, exact to the femtosecond. nullopt
// without a unit, or when it does not fit (±9223 s).
std::optional<Femtos> parse_time_with_unit(std::string_view text);
// The same instant in picoseconds (the CSV readers' ticks; ±106 days).
std::optional<Tick> parse_time_with_unit_ps(std::string_view text);

// A frequency: "16MHz", "8 MHz", "250 kHz", "16e6" (Hz when no unit).
// nullopt when it is not a positive finite one.
std::optional<double> parse_frequency(std::string_view text);

}  // namespace servoscope
