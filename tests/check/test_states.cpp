// Pulses checked against the Para-analyzer state in force, through the whole
// pipeline: generated captures with the state on a PORTD vector, state logs
// and sensor logs.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "servoscope/check/analysis.hpp"
#include "support.hpp"

using namespace servoscope;

namespace {

const Spec& corridor() {
  static const Spec s = load_spec(test::source_path("specs/corridor-robot.toml"));
  return s;
}

// Width in µs the corridor spec gives a state.
long width_of(int state) { return static_cast<long>(corridor().state(state)->width / 1'000'000'000); }

struct Step {
  int frames, state;
  long width_us = -1;  // -1: the state's own width
  int lag = 1;         // frames before the new width reaches the pin
};

// A VCD at 1 µs ticks: servo pin and PORTD. Each step writes PORTD at the
// start of its first frame; the width follows `lag` frames later, as
// double-buffered firmware does. Also writes the matching state log.
std::string make_capture(const std::string& name, const std::vector<Step>& steps) {
  std::string v = "$timescale 1 us $end\n$scope module logic $end\n$var wire 1 ! OC1A $end\n"
                  "$var wire 8 \" PORTD $end\n$upscope $end\n$enddefinitions $end\n$dumpvars\nx!\nbxxxxxxxx \"\n$end\n"
                  "#0\n0!\n";
  std::string log = "time_s,state\n";
  long t = 1000, prev_width = 1500;
  for (const Step& s : steps) {
    const long w = s.width_us >= 0 ? s.width_us : width_of(s.state);
    for (int f = 0; f < s.frames; ++f) {
      if (f == 0) {
        v += fmt::format("#{}\nb{:08b} \"\n", t - 500, s.state);  // the state is decided mid-frame
        log += fmt::format("{:.6f},{}\n", (t - 500) * 1e-6, s.state);
      }
      const long width = f < s.lag ? prev_width : w;
      v += fmt::format("#{}\n1!\n#{}\n0!\n", t, t + width);
      t += 20000;
    }
    prev_width = w;
  }
  test::write_file(name + ".csv", log);
  return test::write_file(name + ".vcd", v);
}

FileResult check(const std::string& file, AnalysisOptions o) {
  o.spec = &corridor();
  o.signal = "OC1A";
  return analyse(file, o);
}

AnalysisOptions by_signal() {
  AnalysisOptions o;
  o.state_signal = "PORTD";
  return o;
}

}  // namespace

TEST(States, CorridorSpecCoversAllTwelveStatesInsideTheManufacturerLimits) {
  const Spec& s = corridor();
  ASSERT_EQ(s.states.size(), 12u);
  for (auto& st : s.states) {
    EXPECT_GE(st.lo(), s.pulse_min - s.tolerance);
    EXPECT_LE(st.hi(), s.pulse_max + s.tolerance);
  }
  EXPECT_EQ(width_of(1), 1500);
  EXPECT_EQ(width_of(5), 1888);  // 160°: 1.8889 ms
  EXPECT_EQ(s.latency_periods, 2);
}

TEST(States, FirmwareThatFollowsItsStatesPasses) {
  std::string f = make_capture("follows", {{30, 1}, {30, 5}, {30, 6}, {30, 9}, {30, 3}});
  FileResult r = check(f, by_signal());
  EXPECT_TRUE(r.passed()) << r.violations.total();
  EXPECT_EQ(r.state_widths[5].count() + r.state_settling[5].count(), 30u);
  EXPECT_EQ(r.state_widths[0].count() + r.state_settling[0].count(), 0u);
  // the same through a state log
  AnalysisOptions o;
  o.states_log = test::temp_dir() / "follows.csv";
  FileResult l = check(f, o);
  EXPECT_TRUE(l.passed());
  EXPECT_EQ(l.state_widths[9].count() + l.state_settling[9].count(), 30u);
}

TEST(States, AWrongWidthAfterTheWindowIsStateWidth) {
  std::string f = make_capture("wrong", {{30, 1}, {30, 5, 1700}});
  FileResult r = check(f, by_signal());
  // the window holds two frames; the 28 pulses after it are wrong, and the
  // change never reached state 5's window
  EXPECT_EQ(r.violations.count(Rule::state_width), 28u);
  EXPECT_EQ(r.violations.count(Rule::state_latency), 1u);
  EXPECT_EQ(r.violations.count_in_state(5, Rule::state_width), 28u);
  EXPECT_EQ(r.violations.count(Rule::pulse_width), 0u);
  const Violation& v = r.violations.kept()[0];
  EXPECT_EQ(v.state, 5);
}

TEST(States, ALateWidthIsStateLatency) {
  // the width arrives 3 frames after the state: outside the 2-frame window
  std::string f = make_capture("late", {{30, 1}, {30, 7, -1, 3}});
  FileResult r = check(f, by_signal());
  EXPECT_EQ(r.violations.count(Rule::state_latency), 1u);
  EXPECT_EQ(r.violations.count(Rule::state_width), 1u);  // the third frame, past the window
  // decided mid-frame, two stale frames fill the two-frame window: late too
  FileResult two = check(make_capture("two", {{30, 1}, {30, 7, -1, 2}}), by_signal());
  EXPECT_EQ(two.violations.count(Rule::state_latency), 1u);
  EXPECT_EQ(two.violations.count(Rule::state_width), 0u);
}

TEST(States, AStateShorterThanItsWindowIsNotJudged) {
  FileResult r = check(make_capture("short", {{30, 1}, {1, 8, 1500}, {30, 1}}), by_signal());
  EXPECT_EQ(r.violations.count(Rule::state_latency), 0u);
  EXPECT_EQ(r.violations.count(Rule::state_width), 0u);
}

TEST(States, NoDecisionPulsesAreHeldToTheManufacturerOnly) {
  FileResult r = check(make_capture("nodecision", {{30, 0, 1234}, {30, 1}}), by_signal());
  EXPECT_TRUE(r.passed());
  EXPECT_EQ(r.state_widths[0].count() + r.state_settling[0].count(), 30u);
  EXPECT_EQ(r.state_widths[1].count() + r.state_settling[1].count(), 30u);  // its first pulse, still 1.234 ms, is inside the window
}

TEST(States, InferredStatesClassifyByWidth) {
  std::string f = make_capture("infer", {{10, 1}, {10, 5}, {5, 0, 1700}});
  AnalysisOptions o;
  o.infer_states = true;
  FileResult r = check(f, o);
  EXPECT_EQ(r.state_widths[1].count() + r.state_settling[1].count(), 11u);  // state 1 and 2 share 1.5 ms: the lower id wins
  EXPECT_EQ(r.state_widths[2].count() + r.state_settling[2].count(), 0u);
  EXPECT_EQ(r.state_widths[5].count() + r.state_settling[5].count(), 10u);
  EXPECT_EQ(r.violations.count(Rule::state_width), 4u);  // 1.7 ms fits no state (the first 1700 frame lags)
  EXPECT_EQ(r.violations.count(Rule::state_latency), 0u);
  EXPECT_EQ(r.violations.kept()[0].state, -1);
}

TEST(States, SensorLogGivesStatesAndChecksParaState) {
  // right side open, left side blocked: μ = 1, λ = 1 → ⊤ (state 3); both open: V (state 1)
  std::string sensors = test::write_file("sensors.csv",
                                         "time_s,s1,s2,s3,s4,s5,s6\n"
                                         "0.0,300,300,300,300,300,300\n"
                                         "0.6005,2,2,2,300,300,300\n");
  std::string f = make_capture("para", {{30, 1}, {30, 3}});
  AnalysisOptions alone;
  alone.sensors_log = sensors;
  FileResult a = check(f, alone);
  EXPECT_TRUE(a.passed()) << a.violations.total();
  EXPECT_EQ(a.state_widths[3].count() + a.state_settling[3].count(), 30u);
  // the firmware says 1 throughout the second half: para-state (and the widths still say 3)
  std::string wrong = make_capture("para-wrong", {{30, 1}, {30, 1, 1750}});
  AnalysisOptions both = by_signal();
  both.sensors_log = sensors;
  FileResult b = check(wrong, both);
  EXPECT_EQ(b.violations.count(Rule::para_state), 1u);
  const Violation* ps = nullptr;
  for (auto& v : b.violations.kept())
    if (v.rule == Rule::para_state) ps = &v;
  ASSERT_NE(ps, nullptr);
  EXPECT_EQ(ps->state, 1);
  EXPECT_EQ(ps->expected, 3);
}

TEST(States, BadStateInputIsRejected) {
  std::string f = make_capture("bad13", {{5, 1}});
  test::write_file("bad13.vcd", test::read_file(f) + "#999999\nb00001101 \"\n");
  // a value above 12 does not abort the file: it is reported, and the
  // verdict is uncertain, never a plain pass
  FileResult r13 = check(f, by_signal());
  ASSERT_EQ(r13.doubts.size(), 1u);
  EXPECT_EQ(r13.doubts[0].figure, "states");
  EXPECT_NE(r13.doubts[0].reason.find("holds 13 here"), std::string::npos) << r13.doubts[0].reason;
  EXPECT_NE(r13.verdict(), "pass");
  AnalysisOptions missing;
  missing.state_signal = "PORTB";
  EXPECT_THROW(check(f, missing), InputError);
  AnalysisOptions neg;
  neg.sensors_log = test::write_file("neg.csv", "time_s,s1,s2,s3,s4,s5,s6\n0,1,2,3,-4,5,6\n");
  try {
    check(f, neg);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), neg.sensors_log + ":2:9: error: negative distance -4 in column s4");
  }
  AnalysisOptions cols;
  cols.sensors_log = test::write_file("cols.csv", "time_s,s1,s2,s3\n0,1,2,3\n");
  EXPECT_THROW(check(f, cols), InputError);
}

// A state on four 1-bit signals, as four GPIOs written by one store reach a
// VCD: four changes at one time stamp. The state is the instant's, once all
// of them are in: 3 → 12 passes through no 15 or 0 (the RP2040 corridor had
// shown a state 15 that never was, and its verdict UNCERTAIN).
TEST(States, StateBitsChangingAtOneInstantAreOneChange) {
  std::string v = "$timescale 1 us $end\n$scope module logic $end\n$var wire 1 ! OC1A $end\n"
                  "$var wire 1 a S0 $end\n$var wire 1 b S1 $end\n$var wire 1 c S2 $end\n$var wire 1 d S3 $end\n"
                  "$upscope $end\n$enddefinitions $end\n#0\n0!\n1a\n1b\n0c\n0d\n";
  long t = 1000;
  auto frames = [&](int n, long width) {
    for (int f = 0; f < n; ++f, t += 20000) v += fmt::format("#{}\n1!\n#{}\n0!\n", t, t + width);
  };
  frames(10, width_of(3));
  // 3 (0011) to 12 (1100), bit by bit at one instant, the set bits first: 1111 on the way
  v += fmt::format("#{}\n1c\n1d\n0a\n0b\n", t - 500);
  frames(10, width_of(12));
  const std::string file = test::write_file("bits-one-instant.vcd", v);
  AnalysisOptions o;
  o.state_signal = "S0,S1,S2,S3";
  const FileResult r = check(file, o);
  EXPECT_TRUE(r.doubts.empty()) << (r.doubts.empty() ? "" : r.doubts[0].reason);
  EXPECT_TRUE(r.warnings.list().empty());
  EXPECT_EQ(r.violations.total(), 0u);
  EXPECT_EQ(r.state_widths[3].count() + r.state_settling[3].count(), 10u);
  EXPECT_EQ(r.state_widths[12].count() + r.state_settling[12].count(), 10u);
  EXPECT_EQ(r.state_widths[15 % 13].count() + r.state_widths[0].count(), 0u);
}
