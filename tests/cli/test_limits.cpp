// The limits a capture, a log, a spec or a schedule may reach (docs/guide.md: Input
// it reads, and what it rejects), one test each: past the limit, a located
// error and exit 2 — never memory exhausted, a wrap, or a minute of work.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "support.hpp"

using namespace servoscope::test;

namespace {

// Runs `args` on a file holding `content` and expects exit 2 with `message` in stderr.
void expect_refused(const std::string& name, const std::string& content, const std::string& args,
                    const std::string& message) {
  const std::string file = write_file("limits/" + name, content);
  auto r = run_servoscope(fmt::format(fmt::runtime(args), fmt::arg("f", file)));
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err.substr(0, 400);
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err.substr(0, 400);
}

const char* kVcdHead = "$timescale 1 s $end\n$var wire 1 ! servo $end\n$enddefinitions $end\n";

}  // namespace

TEST(Limits, VcdLineWithoutANewlineStopsAt16MiB) {
  expect_refused("long.vcd", "$comment " + std::string((16u << 20) + 10, 'a'), "measure '{f}'",
                 ":1: error: line longer than 16 MiB: not a VCD file");
}

TEST(Limits, VcdDeclaresAtMostOneMebiSignals) {
  std::string v = "$timescale 1 us $end\n";
  v.reserve(23u << 20);
  for (std::size_t i = 0; i <= (1u << 20); ++i) v += "$var wire 1 ! a $end\n";
  expect_refused("wide.vcd", v, "measure '{f}' --signal a",
                 ":1048578:1: error: more than 1048576 $var declarations: not a capture servoscope reads");
}

TEST(Limits, VcdIdentifiersAndNamesAtMost4KiB) {
  expect_refused("id.vcd", "$var wire 1 " + std::string(4097, 'i') + " servo $end\n", "measure '{f}'",
                 ":1:1: error: an identifier or a name longer than 4096 bytes");
  expect_refused("name.vcd", "$var wire 1 ! " + std::string(4097, 'n') + " $end\n", "measure '{f}'",
                 ":1:1: error: an identifier or a name longer than 4096 bytes");
}

TEST(Limits, VcdTimeStampsWithin2To62Ticks) {
  // 2^63 is no int64; 2^63 - 1 and 2^62 + 1 are beyond 2^62 ticks — after a
  // first stamp too (the body's fast path), where the check was once missing
  expect_refused("t63.vcd", std::string(kVcdHead) + "#9223372036854775808\n0!\n", "measure '{f}'",
                 ":4:1: error: bad time stamp '#9223372036854775808'");
  expect_refused("t63b.vcd", std::string(kVcdHead) + "#0\n0!\n#9223372036854775807\n1!\n", "measure '{f}'",
                 ":6:1: error: time stamp #9223372036854775807 at 1 s is beyond 2^62 ticks");
  expect_refused("t62.vcd", std::string(kVcdHead) + "#0\n0!\n#4611686018427387905\n1!\n", "measure '{f}'",
                 ":6:1: error: time stamp #4611686018427387905 at 1 s is beyond 2^62 ticks (53375995583650d 07:45:04)");
}

TEST(Limits, CsvLineWithoutANewlineStopsAt1MiB) {
  expect_refused("long.csv", "time,servo\n0," + std::string((1u << 20) + 10, '1'), "measure '{f}'",
                 ":2: error: line longer than 1 MiB: not a CSV export");
}

TEST(Limits, CsvHasAtMost4096Channels) {
  std::string header = "time", row = "0";
  for (int c = 0; c < 4097; ++c) header += fmt::format(",c{}", c), row += ",1";
  expect_refused("cols.csv", header + "\n" + row + "\n", "measure '{f}'",
                 ":1: error: 4097 channels: more than 4096, not a capture servoscope reads");
}

TEST(Limits, CsvHeaderWithin64Lines) {
  std::string text;
  for (int i = 0; i < 100; ++i) text += fmt::format("; comment {}\n", i);
  expect_refused("comments.csv", text + "time,servo\n0,0\n", "measure '{f}'", ":64: error: no data after the ; comment lines");
}

TEST(Limits, CsvHeaderTimingWithinACapturesRange) {
  const std::string tek = "Record Length,2,,0,0,\nSample Interval,{},,0,0,\nTrigger Point,{},,0,0,\nSource,CH1,,0,5,\n";
  expect_refused("interval.csv", fmt::format(fmt::runtime(tek), "2000", "0"), "measure '{f}'",
                 "error: the header gives a sample interval of more than 1000 s");
  expect_refused("trigger.csv", fmt::format(fmt::runtime(tek), "1e-3", "1e12"), "measure '{f}'",
                 "error: the header puts the record's start");
}

TEST(Limits, SpecHasAtMostTwelveStatesOnceEach) {
  const std::string base = read_file(source_path("specs/corridor-robot.toml"));
  expect_refused("s13.toml", base + "\n[[state]]\nid = 13\nangle_deg = 90\n", "spec '{f}'", "error: state id 13 is not 1..12");
  expect_refused("dup.toml", base + "\n[[state]]\nid = 1\nangle_deg = 90\n", "spec '{f}'", "error: state 1 is defined twice");
}

TEST(Limits, ScheduleHasAtMostOneMebiSegments) {
  std::string s;
  s.reserve(9u << 20);
  for (std::size_t i = 0; i <= (1u << 20); ++i) s += "1ms off\n";
  expect_refused("many.txt", s, "generate --spec specs/corridor-robot.toml --schedule '{f}' --to vcd -o /dev/null",
                 ":1048577:1: error: more than 1048576 segments");
}

TEST(Limits, GeneratedRecordAtMost200MegaSamples) {
  auto r = run_servoscope(
      "generate --spec specs/corridor-robot.toml --schedule '1s angle=90' --to tek-tds --sample-interval 1ns -o /dev/null");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("1000000001 samples is more than a scope records (200000000 at most)"), std::string::npos) << r.err;
}

TEST(Limits, TimerTraceRebuildsAtMost1MiPinChangesFasterThanAServo) {
  // mode 14 with TOP = 10 at 16 MHz: an 11-cycle PWM, 1.45 M changes a
  // second; past 1 Mi changes, one per 8192 cycles more is allowed (5.77 M
  // cycles / 8192 = 704 more)
  expect_refused("fast.txt",
                 "# servoscope timer-trace 1\n# clock_hz 16000000\ncycle,register,value\n0,ICR1,10\n0,OCR1A,5\n"
                 "0,TCCR1A,0x82\n0,TCCR1B,0x19\n64000000,TCCR1B,0\n",
                 "measure '{f}'",
                 ":8: error: the registers toggle the pin more than 1048576 times, and more often than once per 8192 "
                 "cycles, by cycle 5771035 (0.360690 s)");
}
