// One capture file, end to end: read it, follow the chosen signal, measure
// every pulse and, given a spec, check it. Constant memory whatever the
// file's length; results in ticks, formatted only by the report writers.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "servoscope/checker.hpp"
#include "servoscope/diagnostic.hpp"
#include "servoscope/pulse.hpp"
#include "servoscope/spec.hpp"

namespace servoscope {

// Receives every pulse as it is measured (e.g. the --pulses writer).
class PulseListener : public PulseSink {
 public:
  virtual void on_start(const std::string& signal, Timescale ts) = 0;
};

struct AnalysisOptions {
  std::string signal;                  // query; "" = the only 1-bit signal
  std::string format;                  // "" = detect from the content
  Polarity polarity = Polarity::high;
  const Spec* spec = nullptr;          // no spec: measure only
  std::size_t max_violations = 1000;   // kept in full; all are counted
  PulseListener* listener = nullptr;
};

struct FileResult {
  std::string file, format, signal;
  Timescale timescale;
  Tick start = 0, end = 0;
  DurationStats width, period;
  ViolationLog violations;
  std::array<bool, kRuleCount> checked{};  // rules the spec enables
  Warnings warnings;

  std::uint64_t pulses() const { return width.count(); }
  bool passed() const { return violations.total() == 0; }
};

// Throws InputError for input that cannot be read.
FileResult analyse(const std::string& file, const AnalysisOptions& options);

}  // namespace servoscope
