// Reports of a Dynamixel bus: the decode listing (a line or a JSON object a
// packet) and the check's text, JSON and JUnit. Ticks become seconds here.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_REPORT
#include "servoscope/base/stage.hpp"
#include <ostream>
#include <string>
#include <string_view>

#include "servoscope/check/serial_check.hpp"
#include "servoscope/serial/serial_capture.hpp"

namespace servoscope {

// "0.001000 s  → ID 1    WRITE Goal Position = 512 (150.1°)   9 bytes"
std::string packet_line(const SerialCapture& c, const dxl::Packet& p, int state);
std::string packet_json(const SerialCapture& c, const dxl::Packet& p, int state);  // one line of JSON
std::string decode_summary(const SerialCapture& c);   // the closing lines of a listing
std::string decode_summary_json(const SerialCapture& c);

std::string serial_violation_line(const SerialResult& r, const SerialViolation& v);
void write_serial_text(std::ostream& out, const SerialResult& r, const Spec& spec, std::size_t max_lines);
std::string serial_json(const SerialResult& r, const Spec& spec);
// JUnit: a <testsuite> a capture (a testcase a rule; not judged: skipped;
// doubts: a failing "evidence" testcase), then the document around them.
struct JunitCounts {
  std::size_t tests = 0, failures = 0, skipped = 0;
  void add(const JunitCounts& o) { tests += o.tests, failures += o.failures, skipped += o.skipped; }
};
JunitCounts write_serial_junit_suite(std::ostream& out, const SerialResult& r, const Spec& spec, double seconds);
void write_serial_junit(std::ostream& out, const std::string& suites, const JunitCounts& n);
// GitHub workflow commands: the first violation of each rule as an error at
// its capture line (then the others, at most `max_per_kind` in all), the
// doubts as warnings, the rules not judged as notices.
void write_serial_annotations(std::ostream& out, const SerialResult& r, std::size_t max_per_kind, std::string_view workspace);
// The step summary's Markdown: the verdict and a row per rule.
void write_serial_markdown(std::ostream& out, const SerialResult& r, const Spec& spec);

}  // namespace servoscope
