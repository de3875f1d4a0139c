// What every report writes the same way: durations with the digits a
// capture's resolution earns, violation lines, "within the resolution", and
// text made safe for XML and HTML.
#include <fmt/format.h>

#include <cstdlib>

#include "servoscope/base/text.hpp"
#include "servoscope/para/para.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope {

// Digits down to a tenth of the resolution: interpolated scope edges resolve
// better than a sample, and VCD ticks are exact.
double shown_time_resolution(const FileResult& r) {
  return r.resolution > r.timescale.fs_per_tick ? seconds_from_femtos(r.resolution) / 10 : r.timescale.tick_seconds();
}

std::string format_file_duration(const FileResult& r, double seconds) {
  return format_duration(seconds, shown_time_resolution(r));
}

std::string unresolved_text(const FileResult& r, const FileResult::Unresolved& u) {
  return fmt::format("≤ {}, one sample: not resolved ({} edge{})",
                     format_duration(r.timescale.seconds(u.bound), r.timescale.tick_seconds(), 0), u.edges,
                     u.edges == 1 ? "" : "s");
}

bool within_resolution(const FileResult& r, const Violation& v) {
  if (v.relation != '<' && v.relation != '>') return false;  // not a measured limit
  // in 128 bits: a measured duration of a long capture times its tick need not fit 64
  const __int128 d = static_cast<__int128>(v.measured) * r.timescale.fs_per_tick - v.limit;
  return (d < 0 ? -d : d) <= r.resolution;
}

std::string rule_counts(const FileResult& r) {
  std::string s;
  for (std::size_t i = 0; i < kRuleCount; ++i)
    if (const auto n = r.violations.count(static_cast<Rule>(i)))
      s += fmt::format("{}{} {}", s.empty() ? "" : ", ", rule_name(static_cast<Rule>(i)), n);
  return s;
}

namespace {
std::size_t distinct_files(const std::vector<FileOutcome>& outcomes) {
  std::size_t files = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) files += i == 0 || outcomes[i].file != outcomes[i - 1].file;
  return files;
}
}  // namespace

std::string outcome_label(const std::vector<FileOutcome>& outcomes, const FileOutcome& o) {
  const std::string signal = o.result ? o.result->signal : std::string();
  if (distinct_files(outcomes) == 1 && !signal.empty()) return signal;
  return signal.empty() ? o.file : o.file + ": " + signal;
}

std::string outcomes_counted(const std::vector<FileOutcome>& outcomes) {
  const std::size_t files = distinct_files(outcomes);
  return files == outcomes.size() ? fmt::format("{} file{}", files, files == 1 ? "" : "s")
                                  : fmt::format("{} signals of {} file{}", outcomes.size(), files, files == 1 ? "" : "s");
}

std::string state_label(int s) { return fmt::format("state {} {}", s, para::state_symbol(s)); }

namespace {
// "Timer2" for "OC2B": whose registers a register-mismatch compares with
std::string timer_of(const std::string& pin) { return pin.size() > 2 ? "Timer" + pin.substr(2, 1) : "timer"; }
}  // namespace

std::string verdict_word(const FileResult& r) {
  return r.verdict() == "pass" ? "PASS" : r.verdict() == "fail" ? "FAIL" : "UNCERTAIN";
}

std::string violation_line(const FileResult& r, const Violation& v) {
  const double res = shown_time_resolution(r);
  const std::string where = v.line ? fmt::format("{}:{}", r.file, v.line) : r.file;
  const std::string at = format_instant(v.at, r.timescale, res);
  const std::string measured = format_duration(r.timescale.seconds(v.measured), res);
  std::string what;
  if (v.rule == Rule::signal)
    what = v.pulses == 0
               ? fmt::format("{} holds no complete pulse in the {} captured (a wrong --signal, a dead pin or an "
                             "unplugged probe? `servoscope signals {}` lists what the file holds)",
                             r.signal.empty() ? "the signal" : r.signal, measured, r.file)
               : fmt::format("{} holds {} complete pulse{} in the {} captured, the spec asks at least {}", r.signal,
                             v.pulses, v.pulses == 1 ? "" : "s", measured, v.limit);
  else if (v.rule == Rule::register_mismatch && v.relation == '!')
    what = fmt::format("no pulse on the pin where the {} registers give {} on {} (the simulator did not draw it, or "
                       "the firmware drives another pin)",
                       timer_of(r.register_pin), format_duration(seconds_from_femtos(v.limit), res), r.register_pin);
  else if (v.rule == Rule::register_mismatch)
    what = fmt::format("{} on the pin where the {} registers give {}", measured, timer_of(r.register_pin),
                       format_duration(seconds_from_femtos(v.limit), res));
  else if (v.rule == Rule::para_state)
    what = fmt::format("logged {}, the Para-analyzer gives {}", state_label(v.state), state_label(v.expected));
  else if (v.relation == '!')
    what = fmt::format("{} fits no state's window", measured);
  else
    what = fmt::format("{} {} {}", measured, v.relation, format_duration(seconds_from_femtos(v.limit), res));
  std::string tail = v.state >= 0 && v.rule != Rule::para_state ? " (" + state_label(v.state) + ")" : "";
  if (r.resolution > r.timescale.fs_per_tick && within_resolution(r, v))
    tail += fmt::format(" (within the {} resolution)", format_duration(seconds_from_femtos(r.resolution), 1e-15, 0));
  return fmt::format("{}: violation: {} {} at {}{}", where, rule_name(v.rule), what, at, tail);
}

std::string xml_escape(std::string_view raw) {
  // well-formed UTF-8 XML whatever the bytes: markup escaped, control
  // characters blanked, invalid UTF-8 as U+FFFD (base/text.hpp)
  const std::string s = valid_utf8(raw);
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t' ? ' ' : c;
    }
  }
  return out;
}

}  // namespace servoscope
