// Captures longer than the 9223 s 64-bit femtoseconds hold: a day of a
// 50 Hz servo at 1 ns (sigrok's and simavr's timescale), a month of timer
// register writes, a scope CSV of three hours. Each is written here from its
// own schedule, in integers, so the truth is the schedule's arithmetic: every
// fault is found at the nanosecond (or cycle) the schedule put it, and its
// report line prints that instant as a clock reads it.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/read/byte_source.hpp"
#include "servoscope/report/report.hpp"
#include "support.hpp"

using namespace servoscope;

namespace {

// "1d 00:26:39.980001234" from whole nanoseconds: the test's own clock.
std::string clock_ns(std::uint64_t ns, int decimals = 9) {
  const std::uint64_t s = ns / 1'000'000'000, frac = ns % 1'000'000'000;
  std::string out = s >= 86400 ? fmt::format("{}d {:02}:{:02}:{:02}", s / 86400, s / 3600 % 24, s / 60 % 60, s % 60)
                               : fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return out + fmt::format(".{:09}", frac).substr(0, static_cast<std::size_t>(decimals) + 1);
}

// Text made a chunk at a time by `more` (false: the end), never all at once:
// the reader sees a stream, as from sigrok-cli's pipe.
class GeneratedSource final : public ByteSource {
 public:
  explicit GeneratedSource(std::function<bool(std::string&)> more) : more_(std::move(more)) {}
  std::string_view next() override {
    buf_.clear();
    while (buf_.size() < (1u << 20) && !ended_) ended_ = !more_(buf_);
    return buf_;
  }

 private:
  std::function<bool(std::string&)> more_;
  std::string buf_;
  bool ended_ = false;
};

const Violation* find(const FileResult& r, Rule rule, Tick at) {
  for (const Violation& v : r.violations.kept())
    if (v.rule == rule && v.at == at) return &v;
  return nullptr;
}

}  // namespace

// 25 hours of frames at 1 ns: 4.5 M pulses of 1.5 ms, each rising 1234 ns
// into its 20 ms frame; three faults far past 9223 s.
TEST(LongCaptures, ADayAt1nsFindsEachFaultAtItsNanosecond) {
  constexpr std::uint64_t kFrame = 20'000'000, kRise = 1234, kFrames = 25ull * 3600 * 50;
  constexpr std::uint64_t kWide = 500'000, kNarrow = 2'000'003, kLost = 4'400'000;  // 10 000 s, 40 000 s, 88 000 s
  std::uint64_t k = 0;
  bool header = true;
  GeneratedSource src([&](std::string& out) {
    if (header) {
      out += "$timescale 1ns $end\n$scope module top $end\n$var wire 1 ! servo $end\n$upscope $end\n"
             "$enddefinitions $end\n#0\n0!\n";
      header = false;
    }
    for (int n = 0; n < 4096 && k < kFrames; ++n, ++k) {
      if (k >= kLost && k < kLost + 3) continue;  // three frames lost: 80 ms without a rise
      const std::uint64_t width = k == kWide ? 2'500'000 : k == kNarrow ? 900'000 : 1'500'000;
      const std::uint64_t t = k * kFrame + kRise;
      fmt::format_to(std::back_inserter(out), "#{}\n1!\n#{}\n0!\n", t, t + width);
    }
    if (k < kFrames) return true;
    fmt::format_to(std::back_inserter(out), "#{}\n", kFrames * kFrame);
    return false;
  });
  const Spec spec = load_spec(test::source_path("specs/hobby-servo-180.toml"));
  AnalysisOptions o;
  o.spec = &spec;
  o.source = &src;
  const FileResult r = analyse("day.vcd", o);

  EXPECT_EQ(r.pulses(), kFrames - 3);
  EXPECT_EQ(r.end, static_cast<Tick>(kFrames * kFrame));
  EXPECT_EQ(r.violations.total(), 3u);
  const struct {
    Rule rule;
    std::uint64_t at_ns;
    const char* figure;
  } expected[] = {
      {Rule::pulse_width, kWide * kFrame + kRise, "pulse-width 2.500 ms > 2.020 ms"},
      {Rule::pulse_width, kNarrow * kFrame + kRise, "pulse-width 900.000 µs < 980.000 µs"},
      {Rule::frame_gap, (kLost - 1) * kFrame + kRise, "frame-gap 80.000 ms > 60.000 ms"},
  };
  for (const auto& e : expected) {
    ASSERT_GT(e.at_ns, 9'223'372'036'854ull);  // past what 64-bit femtoseconds hold
    const Violation* v = find(r, e.rule, static_cast<Tick>(e.at_ns));
    ASSERT_NE(v, nullptr) << rule_name(e.rule) << " at " << e.at_ns << " ns";
    const std::string line = violation_line(r, *v);
    EXPECT_NE(line.find(e.figure), std::string::npos) << line;
    EXPECT_NE(line.find("at " + clock_ns(e.at_ns)), std::string::npos) << line << "\nwant at " << clock_ns(e.at_ns);
  }
  // 1d 00:26:39.980001234: the day is said, every nanosecond kept
  EXPECT_EQ(clock_ns((kLost - 1) * kFrame + kRise), "1d 00:26:39.980001234");
  EXPECT_EQ(format_instant(r.end, r.timescale, r.timescale.tick_seconds()), "1d 01:00:00.000000000");
}

// A month's soak as a firmware timer trace: Timer1 in mode 14 (ICR1 39999,
// /8: 20 ms frames at 16 MHz) runs all month; the firmware drives the servo
// for 2 s every 6 hours and detaches it in between (COM1A = 00, as Arduino's
// Servo.detach() does). On day 29 one frame is 2.5 ms wide. The frame phase
// never moves, so that fault rises exactly 320 000 cycles × its frame number
// after the first pulse.
TEST(LongCaptures, AMonthOfTimerWritesFindsTheFaultOnDay29) {
  constexpr std::uint64_t kFrameCycles = 320'000, kBurstEvery = 6ull * 3600 * 50;  // frames
  constexpr std::uint64_t kBursts = 30 * 4, kBurstFrames = 100;
  constexpr std::uint64_t kFaultBurst = 29 * 4 + 1, kFaultFrame = 50;
  std::string t = "# servoscope timer-trace 1\n# timer atmega328p timer1\n# clock_hz 16000000\ncycle,register,value\n"
                  "0,ICR1,39999\n0,OCR1A,2999\n0,TCCR1A,0x02\n0,TCCR1B,0x1a\n";
  for (std::uint64_t b = 0; b < kBursts; ++b) {
    const std::uint64_t first = b * kBurstEvery;  // the burst's first frame
    // attach half a frame before its first BOTTOM, detach half a frame after its last pulse
    t += fmt::format("{},TCCR1A,0x82\n", first * kFrameCycles - kFrameCycles / 2 + (first == 0 ? kFrameCycles / 2 : 0));
    if (b == kFaultBurst) {
      t += fmt::format("{},OCR1A,4999\n", (first + kFaultFrame - 1) * kFrameCycles + kFrameCycles / 2);
      t += fmt::format("{},OCR1A,2999\n", (first + kFaultFrame) * kFrameCycles + kFrameCycles / 2);
    }
    t += fmt::format("{},TCCR1A,0x02\n", (first + kBurstFrames - 1) * kFrameCycles + kFrameCycles / 2);
  }
  const std::uint64_t end = kBursts * kBurstEvery * kFrameCycles;
  t += fmt::format("{},TCCR1B,0x18\n", end);
  const std::string file = test::write_file("long/month.trace", t);

  // no frame-gap or period: the pin is quiet for six hours between bursts
  const Spec spec = parse_spec("[pulse]\nmin_ms = 1.0\nmax_ms = 2.0\ntolerance_us = 20\n", "soak.toml");
  AnalysisOptions o;
  o.spec = &spec;
  o.format = "timer-trace";
  const FileResult r = analyse(file, o);
  EXPECT_EQ(r.format, "timer-trace");
  // the first BOTTOM comes a frame after the timer starts (it starts at
  // TCNT1 = 0, and OC1A is set when the count wraps): the first burst has 99
  EXPECT_EQ(r.pulses(), kBursts * kBurstFrames - 1);
  EXPECT_EQ(r.width.min(), 3000 * 8);  // (OCR1A + 1) × 8 cycles: 1.5 ms
  EXPECT_EQ(r.width.max(), 5000 * 8);  // the fault: 2.5 ms
  ASSERT_EQ(r.violations.total(), 1u);
  const Violation& v = r.violations.kept().at(0);
  EXPECT_EQ(v.rule, Rule::pulse_width);
  const std::uint64_t frame = kFaultBurst * kBurstEvery + kFaultFrame;
  // the first pulse rises at BOTTOM, cycle 0 or one prescaled tick later
  ASSERT_EQ(r.start, 0);
  const auto first_rise = static_cast<std::uint64_t>(v.at) - frame * kFrameCycles;
  EXPECT_LE(first_rise, 8u);
  // 62.5 ns a cycle: day 29, 06:00:01 on the dot, plus that tick
  EXPECT_EQ(static_cast<std::uint64_t>(v.at) * 625 / 10, (29ull * 86400 + 6 * 3600 + 1) * 1'000'000'000 + first_rise * 625 / 10);
  const std::string line = violation_line(r, v);
  EXPECT_NE(line.find(fmt::format("at {}", clock_ns((29ull * 86400 + 6 * 3600 + 1) * 1'000'000'000 + first_rise * 625 / 10, 7))),
            std::string::npos)
      << line;
  EXPECT_EQ(r.end, static_cast<Tick>(end));
}

// A generic scope CSV whose stamps run from 9200 s (a logger's clock that
// has been running) to 9320 s: past what 64-bit femtoseconds hold, the
// sub-sample crossings stay as precise as at 0 s.
TEST(LongCaptures, AScopeCsvPast9223sKeepsItsSubSampleCrossings) {
  // 100 µs samples; each 1.5 ms pulse's edges fall 2/7 of the way between two
  // samples, where linear interpolation of a two-sample ramp puts them
  constexpr std::uint64_t kFirst = 92'000'000, kRows = 120 * 10'000;  // from 9200 s, for 2 minutes
  std::uint64_t row = 0;
  bool header = true;
  GeneratedSource src([&](std::string& out) {
    if (header) out += "time,servo\n", header = false;
    for (int n = 0; n < 8192 && row < kRows; ++n, ++row) {
      const std::uint64_t in_frame = row % 200;  // 20 ms frames of 200 samples
      const double v = in_frame == 10 ? 1.5 : in_frame == 25 ? 3.5 : (in_frame > 10 && in_frame < 25) ? 5.0 : 0.0;
      const std::uint64_t at = kFirst + row;  // in 100 µs
      fmt::format_to(std::back_inserter(out), "{}.{:04},{}\n", at / 10'000, at % 10'000, v);
    }
    return row < kRows;
  });
  struct Rises final : PulseListener {
    std::vector<Tick> at;
    void on_start(const std::string&, Timescale) override {}
    void on_pulse(const Pulse& p) override {
      if (at.size() < 2000) at.push_back(p.rise);
    }
  } rises;
  AnalysisOptions o;
  o.source = &src;
  o.analog.levels = std::pair{0.0, 5.0};
  o.listener = &rises;
  const FileResult r = analyse("long.csv", o);
  EXPECT_EQ(r.pulses(), kRows / 200);
  EXPECT_EQ(r.timescale.fs_per_tick, 1000);  // picosecond ticks
  EXPECT_EQ(r.start, static_cast<Tick>(kFirst * 100'000'000));
  // each rise 10 + 2/7 samples into its frame, to the picosecond, at 9200 s as at 0 s
  const Tick rise0 = r.start + 1'028'571'429;
  EXPECT_EQ(r.width.min(), r.width.max());
  EXPECT_EQ(r.width.min(), 1'500'000'000);  // 15 samples
  EXPECT_EQ(r.period.min(), 20'000'000'000);
  EXPECT_EQ(r.period.max(), 20'000'000'000);
  ASSERT_EQ(rises.at.size(), 2000u);
  EXPECT_EQ(rises.at[0], rise0);
  EXPECT_EQ(rises.at[1999], rise0 + 1999 * 20'000'000'000ll);  // at 9239.98 s
  EXPECT_EQ(format_instant(rises.at[1999], r.timescale, 1e-5), "2:33:59.981029");
  EXPECT_EQ(r.end, static_cast<Tick>((kFirst + kRows - 1) * 100'000'000));
}

// The serial path past 9223 s: a Dynamixel bus the generator wrote, its
// update 3's checksum corrupted (at 61 ms: 1 ms in, an update every 20 ms),
// moved 10 000 s on (every time stamp plus 10^13 ns, as a capture started
// by a soak's trigger): the bus decodes the same, and the checksum
// violation is told at 10 000.061 s, 2:46:40.061.
TEST(LongCaptures, ABusPast9223sIsDecodedAndJudgedAtItsInstant) {
  const std::string spec = test::source_path("specs/corridor-dynamixel.toml");
  const std::string shortvcd = (test::temp_dir() / "long/bus.vcd").string(), longvcd = (test::temp_dir() / "long/bus-late.vcd").string();
  std::filesystem::create_directories(test::temp_dir() / "long");
  ASSERT_EQ(test::run_servoscope(fmt::format("generate --spec '{}' --schedule '0.2s state=1' --bad-checksum 3 -o '{}'", spec, shortvcd))
                .status,
            0);
  std::string in = test::read_file(shortvcd), out;
  for (std::size_t at = 0; at < in.size();) {
    const std::size_t nl = std::min(in.find('\n', at), in.size());
    const std::string_view line(in.data() + at, nl - at);
    if (line.size() > 1 && line[0] == '#') out += fmt::format("#{}", std::stoull(std::string(line.substr(1))) + 10'000'000'000'000ull);
    else out += line;
    out += '\n';
    at = nl + 1;
  }
  test::write_file("long/bus-late.vcd", out);
  const auto a = test::run_servoscope(fmt::format("check '{}' --spec '{}' --signal DXL --json -", shortvcd, spec));
  const auto b = test::run_servoscope(fmt::format("check '{}' --spec '{}' --signal DXL --json -", longvcd, spec));
  ASSERT_EQ(a.status, 1) << a.err;
  ASSERT_EQ(b.status, 1) << b.err;
  const auto ja = nlohmann::json::parse(a.out)["files"][0], jb = nlohmann::json::parse(b.out)["files"][0];
  EXPECT_EQ(jb["goals"], ja["goals"]);
  EXPECT_EQ(jb["goal_sequence"], ja["goal_sequence"]);
  EXPECT_EQ(jb["violation_counts"], ja["violation_counts"]);
  ASSERT_EQ(jb["violations"].size(), 1u) << b.out;
  EXPECT_EQ(jb["violations"][0]["rule"], "checksum");
  EXPECT_NEAR(ja["violations"][0]["at_s"].get<double>(), 0.061, 1e-9);
  EXPECT_NEAR(jb["violations"][0]["at_s"].get<double>(), 10000.061, 1e-9);
  const auto text = test::run_servoscope(fmt::format("check '{}' --spec '{}' --signal DXL", longvcd, spec));
  EXPECT_NE(text.out.find("violation: checksum at 2:46:40.06100000"), std::string::npos) << text.out;
}
