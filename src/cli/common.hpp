// Options shared by the commands that read captures.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "servoscope/analysis.hpp"

namespace servoscope::cli {

struct CaptureOptions {
  std::string signal, format, polarity = "high";
};

inline void add_capture_options(CLI::App& app, CaptureOptions& o) {
  app.add_option("--signal,-s", o.signal,
                 "Signal to measure: name, dotted path, a bit of a vector (PORTD[1]) or id:CODE. "
                 "Default: the only 1-bit signal.");
  app.add_option("--format", o.format, "Capture format instead of detecting it (see `servoscope formats`).");
  app.add_option("--polarity", o.polarity, "Level of the pulse: high (default) or low for inverted signals.")
      ->check(CLI::IsMember({"high", "low"}));
}

inline AnalysisOptions analysis_options(const CaptureOptions& o) {
  AnalysisOptions a;
  a.signal = o.signal;
  a.format = o.format;
  a.polarity = o.polarity == "low" ? Polarity::low : Polarity::high;
  return a;
}

}  // namespace servoscope::cli
