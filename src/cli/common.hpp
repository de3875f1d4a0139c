// Options shared by the commands that read captures.
#pragma once
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <string>

#include "servoscope/base/units.hpp"
#include "servoscope/check/analysis.hpp"

namespace servoscope::cli {

struct CaptureOptions {
  std::string signal, format, polarity = "high";
  std::string levels, min_width;
  double mid = 50, hysteresis = 10;
  std::string until;
  unsigned jobs = 0;  // threads; 0 = all cores
};

// "50us", "0.05 ms", "50 µs", "2e-5" (seconds) → femtoseconds (base/units);
// throws a usage error.
inline Femtos parse_duration(const std::string& text, const char* option) {
  if (auto d = servoscope::parse_duration(text)) return *d;
  throw CLI::ValidationError(option, "'" + text + "' is not a duration such as 50us, 0.05ms or 2e-5 (units: " +
                                         std::string(kTimeUnits) + ")");
}

// "16MHz", "8 MHz", "16e6", "16000000" → Hz; throws a usage error.
inline double parse_clock(const std::string& text, const char* option) {
  if (auto f = parse_frequency(text)) return *f;
  throw CLI::ValidationError(option, "'" + text + "' is not a clock such as 16MHz");
}

// "0,5" → (0, 5): two levels in volts, LOW < HIGH; throws a usage error.
inline std::pair<double, double> parse_levels(const std::string& text) {
  auto comma = text.find(',');
  double lo = 0, hi = 0;
  auto ok = [](const std::string& s, double& v) {
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  if (comma == std::string::npos || !ok(text.substr(0, comma), lo) || !ok(text.substr(comma + 1), hi) || !(hi > lo))
    throw CLI::ValidationError("--levels", "'" + text + "' must be LOW,HIGH in volts with LOW < HIGH");
  return {lo, hi};
}

inline void add_capture_options(CLI::App& app, CaptureOptions& o) {
  app.add_option("--signal,-s", o.signal,
                 "Signal to measure: name (case ignored when nothing matches exactly), dotted path, a bit of a vector\n"
                 "(PORTD[1]), id:CODE, or the instrument's channel number: 3, CH3 or 'Channel 3' is Saleae's\n"
                 "Channel 3, a scope's CH3. Default: the only 1-bit signal, or a scope's first channel.");
  app.add_option("--format", o.format, "Capture format instead of detecting it (see `servoscope formats`).");
  app.add_option("--polarity", o.polarity, "Level of the pulse: high (default) or low for inverted signals.")
      ->check(CLI::IsMember({"high", "low"}));
  app.add_option("--until", o.until,
                 "How long the recording ran (e.g. 600ms), when the file ends at its last change, as simavr's VCDs\n"
                 "do: a signal that stopped before then is a frame gap.");
  auto* g = app.add_option_group("analog", "Scope captures (volts to edges, IEEE 181):");
  g->add_option("--levels", o.levels, "State levels LOW,HIGH in volts (default: the histogram's modes).");
  g->add_option("--mid", o.mid, "Reference level, % of the amplitude.")->capture_default_str()->check(CLI::Range(1.0, 99.0));
  g->add_option("--hysteresis", o.hysteresis, "Hysteresis band around the reference, % of the amplitude.")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  g->add_option("--min-width", o.min_width, "Drop glitches: edges closer than this (e.g. 50us).");
  app.add_option("--jobs,-j", o.jobs,
                 "Threads (default: all cores). A VCD or scope CSV file of 32 MB or more is read in pieces on\n"
                 "them, with the same result as one thread; check also spreads several files over them.");
}

// --annotations MODE: github always; auto in a GitHub Actions job
// (GITHUB_ACTIONS=true) unless the output is quiet or standard output holds
// the JSON; none never. The workflow commands go to standard output, where
// the runner reads them.
inline bool annotations_wanted(const std::string& mode, bool quiet, bool json_on_stdout) {
  if (mode == "github") {
    if (json_on_stdout) throw CLI::ValidationError("--annotations", "github annotations and --json - cannot share standard output");
    return true;
  }
  const char* gha = std::getenv("GITHUB_ACTIONS");
  return mode == "auto" && gha && std::string_view(gha) == "true" && !quiet && !json_on_stdout;
}

inline AnalysisOptions analysis_options(const CaptureOptions& o) {
  AnalysisOptions a;
  a.signal = o.signal;
  a.format = o.format;
  a.polarity = o.polarity == "low" ? Polarity::low : Polarity::high;
  a.analog.mid = o.mid / 100;
  a.analog.hysteresis = o.hysteresis / 100;
  if (!o.min_width.empty()) a.analog.min_width = parse_duration(o.min_width, "--min-width");
  if (!o.levels.empty()) a.analog.levels = parse_levels(o.levels);
  if (!o.until.empty()) a.until = parse_duration(o.until, "--until");
  a.pieces.jobs = o.jobs;
  // SERVOSCOPE_PIECES=MIN_BYTES,PIECE_BYTES: the tests cut small files
  if (const char* p = std::getenv("SERVOSCOPE_PIECES")) {
    const std::string_view v(p);
    const auto comma = v.find(',');
    std::from_chars(v.data(), v.data() + v.size(), a.pieces.min_bytes);
    if (comma != std::string_view::npos) std::from_chars(v.data() + comma + 1, v.data() + v.size(), a.pieces.piece_bytes);
  }
  return a;
}

}  // namespace servoscope::cli
