// Report writers: human text, JSON and JUnit XML. They format ticks as
// seconds; nothing else in the library does.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_REPORT
#include "servoscope/base/stage.hpp"
#include <cstdio>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/check/analysis.hpp"
#include "servoscope/check/scan.hpp"

namespace servoscope {

// The outcome of one file of a run: a result, or the error that stopped it.
struct FileOutcome {
  std::string file;
  std::optional<FileResult> result;
  std::string error;  // "file:line:col: error: …" when result is empty
  Location error_at;          // … and where, and what, apart
  std::string error_message;
  double seconds = 0;         // the pass over the file, shared evenly by the signals checked in it
  std::string started;        // when it began, UTC, ISO 8601 (JUnit's timestamp)
  std::vector<std::string> attachments;  // plot files drawn for it (JUnit [[ATTACHMENT|path]])
  const Spec* spec = nullptr;  // its own spec (a signal checked against another): nullptr, the run's
  const Spec& spec_or(const Spec& run) const { return spec ? *spec : run; }
};

// PASS, FAIL or UNCERTAIN, as the reports print a verdict.
std::string verdict_word(const FileResult& r);
// "pulse-width 100, end-dwell 1": each rule's violations, those that have any.
std::string rule_counts(const FileResult& r);
// How a run of several results names one: its signal, "file: signal" when
// the run read several files.
std::string outcome_label(const std::vector<FileOutcome>& outcomes, const FileOutcome& o);
// "18 signals of 1 file", "3 files": what a run checked.
std::string outcomes_counted(const std::vector<FileOutcome>& outcomes);

// "file:123: violation: pulse-width 2.503 ms > 2.020 ms at 1.900030 s"
std::string violation_line(const FileResult& r, const Violation& v);
// A limit violated by no more than the capture's resolution (a scope's
// sample interval): a finer capture could give the other verdict.
bool within_resolution(const FileResult& r, const Violation& v);

// The time resolution a file's figures are printed to: a tenth of a scope's
// sample interval (interpolated edges resolve better), else the tick.
double shown_time_resolution(const FileResult& r);
// "state 3 F" (the number and the Para-analyzer's symbol)
std::string state_label(int s);
// A duration of this file as the reports print it: digits down to a tenth of
// its resolution ("2.040 ms" on a 10 µs scope record, "1.50013 ms" at 10 ns).
// Transitions shorter than the samples resolve: "≤ 20 µs, one sample: not
// resolved (145 edges)", as every report says it.
std::string unresolved_text(const FileResult& r, const FileResult::Unresolved& u);
std::string format_file_duration(const FileResult& r, double seconds);
// The horn model's figures as one sentence, which says they are predicted
// ("" without a [servo] table): travel, fastest speed, time moving, at a stop
// and pressing on one, and the charge drawn there.
std::string horn_text(const FileResult& r);
std::string horn_text(const HornFigures& h, Timescale ts, double resolution_s);  // (a bus's)
// With a world: where the robot went, and where its figures come from.
std::string track_text(const FileResult& r);
// A state's settling on the horn: "3: 43.2 ms … 134.9 ms, 1 overtaken", "-".
std::string horn_settling_text(const FileResult& r, int state);
std::string horn_settling_text(const std::array<DurationStats, 13>& settling, const std::array<std::uint64_t, 13>& overtaken,
                               int state, Timescale ts, double resolution_s);

void write_measure_text(std::ostream& out, const FileResult& r);
void write_spec_text(std::ostream& out, const Spec& spec);
// `max_lines` violation lines per rule and file are printed (0 = all).
void write_check_text(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec,
                      std::size_t max_lines);

// `servoscope scan`: a line a channel, and a summary.
void write_scan_text(std::ostream& out, const ScanResult& r);
std::string json_scan(const ScanResult& r);

// JSON object of one file (keys in seconds); see README for the schema.
std::string json_result(const FileResult& r, const Spec* spec);
// An array when there are several results, the object itself for one.
std::string json_results(const std::vector<FileOutcome>& outcomes, const Spec* spec);

// Appends ticks as exact decimal seconds ("0.00046649"): integer arithmetic,
// no rounding, and several times faster than printing a double.
void append_seconds(std::string& out, Tick ticks, Timescale ts);

// Streams `"pulses":[…]` inside a measure JSON object, pulse by pulse, in
// constant memory.
class JsonPulseWriter final : public PulseListener {
 public:
  JsonPulseWriter(std::FILE* out, std::string file) : out_(out), file_(std::move(file)) {}
  ~JsonPulseWriter() override;
  void on_start(const std::string& signal, Timescale ts) override;
  void on_pulse(const Pulse& p) override;
  // Writes the summary keys and closes the object.
  void finish(const FileResult& r);

 private:
  void flush();
  std::FILE* out_;
  std::string file_;
  Timescale ts_;
  bool first_ = true;
  std::string buf_;
};

// Text for XML and HTML: & < > " ' escaped, control characters blanked.
std::string xml_escape(std::string_view s);

void write_junit(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec);

}  // namespace servoscope
