// A verdict you can bet a robot on: captures that would have given a
// confident wrong answer, each built in the layout of the instrument
// concerned, must fail or say why the figures cannot be trusted.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "support.hpp"

using namespace servoscope::test;

namespace {

const char* kSpec = "[pulse]\nmin_ms = 1.0\nmax_ms = 2.0\ntolerance_us = 20\n";

// A VCD of `n` 1.5 ms pulses every 20 ms at 1 µs, on a 1 s capture.
std::string vcd_pulses(int n) {
  std::string s = "$timescale 1us $end\n$scope module top $end\n$var wire 1 ! servo $end\n$upscope $end\n"
                  "$enddefinitions $end\n#0\n0!\n";
  for (int i = 0; i < n; ++i) s += fmt::format("#{}\n1!\n#{}\n0!\n", 1000 + i * 20000, 2500 + i * 20000);
  return s + "#1000000\n";
}

}  // namespace

// No pulses on the chosen signal is a failure whatever the spec: a flat pin
// in a simavr VCD, a flat Rigol channel, a flat logic-analyser column.
TEST(Trust, NoPulsesFailsWhateverTheSpec) {
  const std::string spec = write_file("trust/pulse-only.toml", kSpec);
  std::string rigol = "X,CH1,Start,Increment,\nSequence,Volt,-6.000000e-03,1.000000e-05\n";
  for (int i = 0; i < 2000; ++i) rigol += fmt::format("{},-4.00e-01,\n", i);  // a probe on a quiet pin
  std::string saleae = "Time [s],Channel 0,Channel 1\n0.000000000,0,1\n";
  for (int i = 1; i <= 50; ++i) saleae += fmt::format("{:.9f},0,{}\n", i * 0.02, i % 2);  // channel 1 toggles, 0 is flat
  const std::pair<std::string, std::string> cases[] = {
      {write_file("trust/flat.vcd", vcd_pulses(0)), ""},
      {write_file("trust/DS1Z_flat.csv", rigol), ""},
      {write_file("trust/saleae-flat.csv", saleae), "--signal 'Channel 0'"},
  };
  for (const auto& [file, extra] : cases) {
    auto r = run_servoscope(fmt::format("check '{}' --spec '{}' {} --json '{}.json'", file, spec, extra, file));
    EXPECT_EQ(r.status, 1) << file << "\n" << r.out << r.err;
    EXPECT_NE(r.out.find("violation: signal"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("holds no complete pulse"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("servoscope signals"), std::string::npos) << r.out;
    const std::string json = read_file(file + ".json");
    EXPECT_NE(json.find("\"verdict\": \"fail\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"signal\": 1"), std::string::npos) << json;
  }
}

// [pulse].min_count asks for more than one pulse: three pulses pass a
// minimum of three and fail a minimum of four, with the count in the message.
TEST(Trust, MinCountIsTheFewestPulsesThatPass) {
  const std::string file = write_file("trust/three.vcd", vcd_pulses(3));
  const std::string three = write_file("trust/min3.toml", std::string(kSpec) + "min_count = 3\n");
  const std::string four = write_file("trust/min4.toml", std::string(kSpec) + "min_count = 4\n");
  EXPECT_EQ(run_servoscope(fmt::format("check '{}' --spec '{}'", file, three)).status, 0);
  auto r = run_servoscope(fmt::format("check '{}' --spec '{}'", file, four));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("holds 3 complete pulses in the 1.000 s captured, the spec asks at least 4"), std::string::npos)
      << r.out;
  const std::string bad = write_file("trust/min0.toml", std::string(kSpec) + "min_count = 0\n");
  auto e = run_servoscope(fmt::format("check '{}' --spec '{}'", file, bad));
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("min0.toml:5:"), std::string::npos) << e.err;
}

namespace {

// A scope record of 1.5 ms pulses every 20 ms at 10 µs a sample, 0 / 3.3 V:
// sample i's value, as an exact decimal-friendly integer phase.
double servo_volts(int i) {
  const int ph = i % 2000;  // 2000 samples = 20 ms
  return ph >= 100 && ph < 250 ? 3.3 : 0.0;
}

// Keysight InfiniiVision's layout (scope_16_1.csv): x-axis,1 / second,Volt,
// explicit signs and engineering exponents; `bad` maps sample → text.
std::string keysight(int n, const std::map<int, std::string>& bad) {
  std::string s = "x-axis,1\r\nsecond,Volt\r\n";
  for (int i = 0; i < n; ++i) {
    auto b = bad.find(i);
    s += fmt::format("{:+.6E},{}\r\n", i * 10e-6, b != bad.end() ? b->second : fmt::format("{:+.6E}", servo_volts(i)));
  }
  return s;
}

nlohmann::json measure_json(const std::string& file) {
  auto r = run_servoscope(fmt::format("measure '{}' --pulses --json -", file));
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out.empty() ? "{}" : r.out);
}

}  // namespace

// NaN, ±Inf, values beyond float range and Keysight's 9.9E+37 overrange mark
// never crash: they are counted (first line), left out of the levels, and
// break the pulse train — the pulse they fall in is not measured, every other
// pulse measures as in the clean record.
TEST(Trust, OverrangeAndNonFiniteSamplesBreakThePulseTrain) {
  const std::string clean = write_file("trust/ks-clean.csv", keysight(10000, {}));
  // samples 4150–4152 sit inside the third pulse (4100..4249); the others in low phases
  const std::map<int, std::string> bad{{4150, "+9.9E+37"}, {4151, "+9.9E+37"}, {4152, "+9.9E+37"},
                                       {6500, "nan"},      {7000, "inf"},      {7500, "-inf"},
                                       {8500, "1e39"}};
  const std::string dirty = write_file("trust/ks-overrange.csv", keysight(10000, bad));
  const auto c = measure_json(clean), d = measure_json(dirty);
  ASSERT_EQ(c["count"], 5);
  ASSERT_EQ(d["count"], 4);  // the pulse with the overrange samples is not measured
  const auto& cp = c["pulses"];
  const auto& dp = d["pulses"];
  for (std::size_t i = 0, k = 0; i < 5; ++i) {
    if (i == 2) continue;
    EXPECT_EQ(dp[k]["rise_s"], cp[i]["rise_s"]) << i;
    EXPECT_EQ(dp[k]["width_s"], cp[i]["width_s"]) << i;
    ++k;
  }
  EXPECT_EQ(d["levels_v"], c["levels_v"]);  // the levels are the clean record's
  auto r = run_servoscope(fmt::format("measure '{}'", dirty));
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("ks-overrange.csv:4153: warning: column 2: 7 samples are NaN, ±Inf or overrange"), std::string::npos)
      << r.out;
  // the time column is held to more: a NaN time is a located error
  const std::string badtime = write_file("trust/nan-time.csv", "time,v\n0,0\nnan,1\n");
  auto e = run_servoscope(fmt::format("measure '{}'", badtime));
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("nan-time.csv:3:1: error: time 'nan' is not a number"), std::string::npos) << e.err;
}

// Tektronix TDS records are timed by their header (Sample Interval): rows
// whose value is empty are skipped but keep their place, so a 1.5 ms pulse
// stays 1.5 ms and a 20 ms frame 20 ms; all are told in one warning.
TEST(Trust, HeaderTimedRecordsKeepTheirTimeAcrossEmptyRows) {
  auto tds = [](bool holes) {
    std::string s;
    const char* hdr[][2] = {{"Record Length", "6.000000e+03"}, {"Sample Interval", "1.000000e-05"},
                            {"Trigger Point", "0.000000000000e+00"}, {"Source", "CH1"}, {"Horizontal Units", "s"}};
    for (int i = 0; i < 6000; ++i) {
      if (i < 5) s += fmt::format("{},{},,", hdr[i][0], hdr[i][1]);
      else s += ",,,";
      const bool hole = holes && i >= 500 && i < 510;  // ten rows in the first frame's low phase
      s += hole ? fmt::format("{:16.12f},,\r\n", i * 10e-6) : fmt::format("{:16.12f},{:9.5f},\r\n", i * 10e-6, servo_volts(i));
    }
    return s;
  };
  const auto c = measure_json(write_file("trust/tds-clean.csv", tds(false)));
  const std::string holed = write_file("trust/tds-holes.csv", tds(true));
  const auto d = measure_json(holed);
  ASSERT_EQ(d["count"], c["count"]);
  EXPECT_EQ(d["width_s"], c["width_s"]);
  EXPECT_EQ(d["period_s"], c["period_s"]);
  EXPECT_NEAR(d["period_s"]["min"].get<double>(), 20e-3, 1e-9);
  EXPECT_NEAR(d["width_s"]["min"].get<double>(), 1.5e-3, 10e-6);
  auto r = run_servoscope(fmt::format("measure '{}'", holed));
  EXPECT_NE(r.out.find("tds-holes.csv:501:21: warning: empty values: 10 rows skipped"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("time column says"), std::string::npos) << r.out;  // the header's timing and the column agree
}

// A 1 MS/s single-shot record that starts at power-on: 0.3 s of noise about
// 0 V before the servo's first pulse. Its levels come from the whole record,
// and it measures as the same servo started at t = 0 does.
TEST(Trust, ALateServoMeasuresAsIfItStartedAtZero) {
  std::filesystem::create_directories(temp_dir() / "trust");
  const std::string late = (temp_dir() / "trust/late.csv").string(), early = (temp_dir() / "trust/early.csv").string();
  for (const auto& [file, schedule] : {std::pair{late, "0.3s off; 0.4s angle=90"}, std::pair{early, "0.4s angle=90"}}) {
    auto g = run_servoscope(fmt::format("generate --spec specs/hobby-servo-180.toml --schedule '{}' --to generic "
                                        "--sample-interval 1us --seed 7 -o '{}'",
                                        schedule, file));
    ASSERT_EQ(g.status, 0) << g.err;
  }
  const auto l = measure_json(late), e = measure_json(early);
  ASSERT_EQ(l["count"], 20);  // the schedule's 0.4 s at 20 ms
  ASSERT_EQ(e["count"], 20);
  for (const char* k : {"min", "max"}) {
    EXPECT_NEAR(l["width_s"][k].get<double>(), 1.5e-3, 1e-6) << k;  // within one sample interval
    EXPECT_NEAR(l["width_s"][k].get<double>(), e["width_s"][k].get<double>(), 1e-6) << k;
    EXPECT_NEAR(l["period_s"][k].get<double>(), 20e-3, 1e-6) << k;
  }
  EXPECT_NEAR(l["levels_v"]["low"].get<double>(), e["levels_v"]["low"].get<double>(), 0.05);
  EXPECT_NEAR(l["levels_v"]["high"].get<double>(), e["levels_v"]["high"].get<double>(), 0.05);
  EXPECT_TRUE(l["levels_v"].contains("surveyed_samples"));
  EXPECT_FALSE(l.contains("uncertain")) << l.dump();
  // checked, the only violation is the truth: 0.3 s without a pulse is a frame gap
  auto c = run_servoscope(fmt::format("check '{}' --spec specs/hobby-servo-180.toml --json -", late));
  EXPECT_EQ(c.status, 1) << c.out;
  const auto cj = nlohmann::json::parse(c.out);
  EXPECT_EQ(cj["violation_counts"]["frame-gap"], 1);
  EXPECT_EQ(cj["violation_counts"]["pulse-width"], 0);
  EXPECT_EQ(cj["violation_counts"]["period"], 0);
}

namespace {

// A generic time,value CSV of n samples every dt seconds.
std::string generic_csv(int n, double dt, const std::function<double(double)>& v, const char* time_format = "{:.9f}") {
  std::string s = "time,ch1\n";
  for (int i = 0; i < n; ++i) s += fmt::format(fmt::runtime(std::string(time_format) + ",{:.5f}\n"), i * dt, v(i * dt));
  return s;
}

}  // namespace

// Shapes that are not two levels, and time printed too coarsely: the report
// says why the figures cannot be trusted, in text, JSON and JUnit, and the
// verdict is "uncertain" (exit 1), never PASS.
TEST(Trust, ShapesThatAreNotTwoLevelsAreUncertain) {
  const double pi = 3.14159265358979;
  const char* spec = "[pulse]\nmin_ms = 1\nmax_ms = 30\n";  // wide enough that no width rule fails
  const std::string sp = write_file("trust/wide.toml", spec);
  struct Case {
    std::string name, figure;
    std::string text;
  } cases[] = {
      {"sine", "levels", generic_csv(20000, 10e-6, [&](double t) { return 2.5 + 2.5 * std::sin(2 * pi * 25 * t); })},
      {"triangle", "levels", generic_csv(20000, 10e-6, [](double t) {
         const double ph = std::fmod(t * 25, 1.0);
         return 5 * (ph < 0.5 ? 2 * ph : 2 - 2 * ph);
       })},
      // an RC low-pass of τ = 2 ms on a 5 ms pulse every 40 ms: 10–90 % takes 4.4 ms
      {"rc", "edges", generic_csv(40000, 10e-6, [](double t) {
         const double ph = std::fmod(t, 40e-3);
         return ph < 5e-3 ? 5 * (1 - std::exp(-ph / 2e-3)) : 5 * (1 - std::exp(-5e-3 / 2e-3)) * std::exp(-(ph - 5e-3) / 2e-3);
       })},
      // 1.5 ms pulses sampled every 10 µs, the time printed to 0.1 ms: nine steps in ten are zero
      {"coarse", "time", generic_csv(8000, 10e-6, [](double t) { return std::fmod(t, 20e-3) < 1.5e-3 ? 5.0 : 0.0; }, "{:.4f}")},
  };
  for (auto& c : cases) {
    const std::string file = write_file("trust/" + c.name + ".csv", c.text);
    auto r = run_servoscope(fmt::format("check '{}' --spec '{}' --json '{}.json' --junit '{}.xml'", file, sp, file, file));
    EXPECT_EQ(r.status, 1) << c.name << "\n" << r.out;
    EXPECT_NE(r.out.find(": UNCERTAIN  signal"), std::string::npos) << c.name << "\n" << r.out;
    EXPECT_NE(r.out.find(fmt::format("  {:<18}UNCERTAIN: ", c.figure)), std::string::npos) << c.name << "\n" << r.out;
    EXPECT_NE(r.out.find("1 uncertain"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(read_file(file + ".json"));
    EXPECT_EQ(j["verdict"], "uncertain") << c.name;
    ASSERT_TRUE(j.contains("uncertain")) << c.name;
    bool found = false;
    for (auto& d : j["uncertain"]) found = found || d["figure"] == c.figure;
    EXPECT_TRUE(found) << c.name << ": " << j["uncertain"].dump();
    EXPECT_EQ(j["width_s"]["uncertain"], true);
    EXPECT_FALSE(j["warnings"].empty());
    const std::string xml = read_file(file + ".xml");
    EXPECT_NE(xml.find("name=\"evidence\""), std::string::npos) << xml;
    EXPECT_NE(xml.find("<failure type=\"uncertain\""), std::string::npos) << xml;
  }
  // and a clean pulse train of the same kind is not in doubt
  const std::string ok = write_file("trust/square.csv", generic_csv(8000, 10e-6, [](double t) {
                                      return std::fmod(t, 20e-3) < 1.5e-3 ? 5.0 : 0.0;
                                    }));
  auto r = run_servoscope(fmt::format("check '{}' --spec '{}'", ok, sp));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("UNCERTAIN"), std::string::npos) << r.out;
}

// The per-state table never contradicts its verdict: on the corridor's timer
// trace every state passes, so every judged width lies in its state's
// window; the pulses of the latency windows (state 1 reaches 1.889 ms while
// the servo turns back from state 5) are listed apart, as settling.
TEST(Trust, PerStateTablesNeverContradictTheirVerdict) {
  auto r = run_servoscope("check captures/timer-trace/corridor.txt --spec specs/corridor-robot.toml --state-signal PORTD --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::uint64_t settling = 0;
  for (auto& s : j["states"]) {
    if (s["window_s"].is_null()) continue;  // state 0: the manufacturer's limits only
    ASSERT_EQ(s["verdict"], "pass") << s.dump();
    const double lo = s["window_s"][0].get<double>(), hi = s["window_s"][1].get<double>();
    EXPECT_GE(s["width_s"]["min"].get<double>(), lo - 1e-12) << s.dump();
    EXPECT_LE(s["width_s"]["max"].get<double>(), hi + 1e-12) << s.dump();
    settling += s["settling"]["pulses"].get<std::uint64_t>();
  }
  EXPECT_GT(settling, 0u);
  EXPECT_NEAR(j["states"][1]["settling"]["width_s"]["max"].get<double>(), 1.889e-3, 1e-6);  // state 1, from state 5
}

// Exact time at every timescale: 1 s and 100 s ticks over spans of hours,
// a time stamp past 2^62 ticks is a located error,
// and time columns name their unit or are refused with the units listed.
TEST(Trust, LongSpansAndTimeUnitsAreExactOrRefused) {
  for (const auto& [scale, tick_s] : {std::pair{"1 s", 1.0}, std::pair{"100 s", 100.0}}) {
    // a 1-tick pulse every 2 ticks for 9000 s
    const long n = static_cast<long>(9000 / tick_s);
    std::string v = fmt::format("$timescale {} $end\n$var wire 1 ! p $end\n$enddefinitions $end\n#0\n0!\n", scale);
    for (long t = 0; t + 2 <= n; t += 2) v += fmt::format("#{}\n1!\n#{}\n0!\n", t + 1, t + 2);
    const std::string file = write_file(fmt::format("trust/long-{}.vcd", tick_s), v);
    const auto j = measure_json(file);
    EXPECT_EQ(j["count"], n / 2) << scale;
    EXPECT_DOUBLE_EQ(j["width_s"]["min"].get<double>(), tick_s) << scale;
    EXPECT_DOUBLE_EQ(j["width_s"]["max"].get<double>(), tick_s) << scale;
    EXPECT_DOUBLE_EQ(j["period_s"]["mean"].get<double>(), 2 * tick_s) << scale;
    EXPECT_DOUBLE_EQ(j["end_s"].get<double>(), static_cast<double>(n) * tick_s) << scale;
    auto c = run_servoscope(fmt::format("check '{}' --spec specs/hobby-servo-180.toml --json -", file));
    EXPECT_EQ(c.status, 1) << scale;  // 1 s pulses are no servo's: a located pulse-width failure, not a wrap
  }
  const std::string huge = write_file("trust/huge.vcd", "$timescale 1 s $end\n$var wire 1 ! p $end\n$enddefinitions $end\n"
                                                        "#0\n0!\n#9223372036854775807\n1!\n");
  auto e = run_servoscope(fmt::format("measure '{}'", huge));
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("huge.vcd:6:1: error: time stamp #9223372036854775807 at 1 s is beyond 2^62 ticks"), std::string::npos)
      << e.err;
  // time columns: usual unit spellings are read, a column without a known unit is refused
  for (const auto& [name, step] : {std::pair{"time_usec", 1e-6}, std::pair{"Time (min)", 60.0}, std::pair{"time_ms", 1e-3}}) {
    const std::string f = write_file(fmt::format("trust/unit-{}.csv", step), fmt::format("{},v\n0,0\n1,5\n2,0\n3,5\n", name));
    const auto j = measure_json(f);
    EXPECT_NEAR(j["width_s"]["min"].get<double>(), step, step * 1e-9) << name;
  }
  const std::string ts = write_file("trust/timestamp.csv", "Timestamp,v\n0,0\n1,5\n");
  auto u = run_servoscope(fmt::format("measure '{}'", ts));
  EXPECT_EQ(u.status, 2);
  EXPECT_NE(u.err.find("timestamp.csv:1: error: the time column 'Timestamp' names no unit"), std::string::npos) << u.err;
  EXPECT_NE(u.err.find("units: s, ms, us"), std::string::npos) << u.err;
}

// A generic CSV stamped in Unix epoch seconds with µs steps: the stamps are
// counted from the first one in exact decimal, so the µs steps survive.
TEST(Trust, EpochTimeStampsKeepTheirMicroseconds) {
  std::string s = "time,servo\n";
  for (int i = 0; i < 60000; ++i) s += fmt::format("{}.{:06d},{}\n", 1700000000 + i / 1000000, i % 1000000, servo_volts(i / 10));
  const std::string file = write_file("trust/epoch.csv", s);
  const auto j = measure_json(file);
  ASSERT_EQ(j["count"], 3);  // pulses at 1, 21, 41 ms: 1.5 ms each (servo_volts of a 10 µs index)
  EXPECT_NEAR(j["width_s"]["min"].get<double>(), 1.5e-3, 1e-6);
  EXPECT_NEAR(j["width_s"]["max"].get<double>(), 1.5e-3, 1e-6);
  EXPECT_NEAR(j["period_s"]["mean"].get<double>(), 20e-3, 1e-9);
  EXPECT_DOUBLE_EQ(j["start_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["end_s"].get<double>(), 59999e-6, 1e-12);
  bool told = false;
  for (auto& w : j["warnings"]) told = told || w["message"].get<std::string>().find("epoch time?") != std::string::npos;
  EXPECT_TRUE(told) << j["warnings"].dump();
}

// The smaller points: a VCD cut inside its last time stamp says so; pulses
// of 0 s are told; `servoscope … | head` stops quietly, as Unix tools do.
TEST(Trust, TruncationZeroWidthsAndClosedPipesAreHandledAsATool) {
  const std::string cut = write_file("trust/cut.vcd", "$timescale 1us $end\n$var wire 1 ! a $end\n$enddefinitions $end\n"
                                                      "#100\n1!\n#200\n0!\n#123456\n1!\n#12");
  auto c = run_servoscope(fmt::format("measure '{}'", cut));
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("cut.vcd:10:1: error: file ends inside a time stamp"), std::string::npos) << c.err;
  const std::string zero = write_file("trust/zero.vcd", "$timescale 1us $end\n$var wire 1 ! a $end\n$enddefinitions $end\n"
                                                        "#0\n0!\n#100\n1!\n0!\n#200\n1!\n#1700\n0!\n#3000\n");
  auto z = run_servoscope(fmt::format("measure '{}'", zero));
  EXPECT_EQ(z.status, 0) << z.err;
  EXPECT_NE(z.out.find("1 pulse of 0 s, the first here: rise and fall at the same instant"), std::string::npos) << z.out;
  const std::string err = (temp_dir() / "trust/pipe.err").string();
  const std::string cmd = fmt::format("'{}' measure '{}' --pulses 2>'{}' | head -1 >/dev/null", binary(),
                                      source_path("captures/simavr/sweep.vcd"), err);
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read_file(err), "");  // no "Broken pipe" message
}

// A record with more than 1 % of its rows empty is not a sound record: the
// verdict is uncertain, never PASS, whatever the widths say.
TEST(Trust, ARecordFullOfHolesIsUncertain) {
  std::string s = "time,ch1\n";
  for (int i = 0; i < 8000; ++i)
    s += i % 20 == 7 ? fmt::format("{:.6f},\n", i * 10e-6) : fmt::format("{:.6f},{}\n", i * 10e-6, servo_volts(i));
  const std::string file = write_file("trust/holes.csv", s);
  auto r = run_servoscope(fmt::format("check '{}' --spec specs/hobby-servo-180.toml --json -", file));
  EXPECT_EQ(r.status, 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["verdict"], "uncertain") << j.dump();
  EXPECT_EQ(j["uncertain"][0]["figure"], "rows");
}

// A simavr VCD ends at its last change: a signal that stopped 100 ms into a
// 600 ms run looks like a 100 ms capture. --until gives the run's length,
// and the silence after the last pulse is the frame gap it is.
TEST(Trust, UntilGivesTheRunItsTrueEnd) {
  const std::string spec = write_file("trust/gap.toml", std::string(kSpec) + "[period]\nmax_gap_ms = 60\n");
  std::string v = "$timescale 1us $end\n$var wire 1 ! servo $end\n$enddefinitions $end\n#0\n0!\n";
  for (int i = 0; i < 5; ++i) v += fmt::format("#{}\n1!\n#{}\n0!\n", 1000 + i * 20000, 2500 + i * 20000);
  const std::string vcd = write_file("trust/stops.vcd", v);  // last change at 82.5 ms
  auto quiet = run_servoscope(fmt::format("check '{}' --spec '{}'", vcd, spec));
  EXPECT_EQ(quiet.status, 0) << quiet.out;  // what the file alone can tell
  auto until = run_servoscope(fmt::format("check '{}' --spec '{}' --until 600ms --json -", vcd, spec));
  EXPECT_EQ(until.status, 1) << until.out;
  const auto j = nlohmann::json::parse(until.out);
  EXPECT_EQ(j["violation_counts"]["frame-gap"], 1);
  EXPECT_DOUBLE_EQ(j["end_s"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["violations"][0]["measured"].get<double>(), 0.6 - 0.081);  // from the last rise
  auto early = run_servoscope(fmt::format("check '{}' --spec '{}' --until 50ms", vcd, spec));
  EXPECT_EQ(early.status, 0);
  EXPECT_NE(early.out.find("past --until 0.050000 s: its own end is used"), std::string::npos) << early.out;
}

// Several 1-bit signals and no --signal: with the Timer1 registers traced,
// the one named OC1A is the pin they drive, chosen and said so; without
// the registers there is no telling, and the user is asked.
TEST(Trust, OC1AIsTheDefaultPinWhenTimer1IsTraced) {
  const std::string spec = source_path("specs/corridor-robot.toml");
  auto with_pins = [](std::string vcd) {
    const std::string oc1a = "$var wire 1 ! OC1A $end\n";
    vcd.replace(vcd.find(oc1a), oc1a.size(), oc1a + "$var wire 1 ) PB2 $end\n$var wire 1 * PB5 $end\n");
    return vcd;
  };
  const std::string traced = write_file("trust/three-pins.vcd", with_pins(read_file(source_path("captures/simavr/corridor.vcd"))));
  auto r = run_servoscope(fmt::format("check '{}' --spec '{}' --junit -", traced, spec));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("classname=\"" + traced + ":logic.OC1A\""), std::string::npos) << r.out.substr(0, 600);
  auto t = run_servoscope(fmt::format("check '{}' --spec '{}'", traced, spec));
  EXPECT_NE(t.out.find("logic.OC1A of the 3 1-bit signals chosen: the compare output the traced Timer1 registers drive"),
            std::string::npos) << t.out;
  // sweep.vcd traces OCR1AL/H but not TCCR1B: no Timer1 to go by, so the
  // channels are scanned, and OC1A is the only one that looks like a servo
  const std::string untraced = write_file("trust/three-pins-untraced.vcd", with_pins(read_file(source_path("captures/simavr/sweep.vcd"))));
  auto u = run_servoscope(fmt::format("check '{}' --spec '{}'", untraced, spec));
  EXPECT_EQ(u.status, 0) << u.err;
  EXPECT_NE(u.out.find("logic.OC1A chosen of 3 channels: the only one that looks like a servo signal (170 pulses"),
            std::string::npos) << u.out;
  // two pins that both look like servos: neither is picked, each is described
  std::string two;
  const std::string sweep = read_file(source_path("captures/simavr/sweep.vcd"));
  for (std::string_view rest = sweep; !rest.empty();) {
    const std::string_view line = rest.substr(0, rest.find('\n'));
    rest.remove_prefix(std::min(rest.size(), line.size() + 1));
    two += std::string(line) + "\n";
    if (line == "$var wire 1 ! OC1A $end") two += "$var wire 1 ) OC1B $end\n";
    if (line == "0!" || line == "1!" || line == "x!") two += std::string(1, line[0]) + ")\n";  // the same pulses
  }
  auto both = run_servoscope(fmt::format("check '{}' --spec '{}'", write_file("trust/two-servos.vcd", two), spec));
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("2 channels, 2 of them like a servo signal by the spec; choose one with --signal:\n"
                          "  logic.OC1A: 170 pulses of 1–2.01 ms every 20 ms — a servo signal"),
            std::string::npos) << both.err;
}

// A transition the samples cannot resolve is no measurement: ideal edges
// sampled every 20 µs put the 10 % and 90 % crossings between the same two
// samples, where interpolation would give 16 µs (80 % of the interval)
// whatever the real edge. Every format says "≤ 20 µs, one sample: not
// resolved" instead, and the edge-speed doubt does not take the bound for a
// speed. A 100 µs edge (the generator's --rise-time) at 10 µs a sample is
// resolved and measured.
TEST(Trust, ATransitionWithinOneSampleIsNotResolved) {
  const std::string spec = source_path("specs/hobby-servo-180.toml");
  const std::string sharp = (temp_dir() / "trust-sharp.csv").string(), slow = (temp_dir() / "trust-slow.csv").string();
  ASSERT_EQ(run_servoscope(fmt::format("generate --spec '{}' --schedule '0.2s angle=90' --to tek-tds --sample-interval 20us "
                                       "--noise 0 -o '{}'", spec, sharp)).status, 0);
  ASSERT_EQ(run_servoscope(fmt::format("generate --spec '{}' --schedule '0.2s angle=90' --to tek-tds --sample-interval 10us "
                                       "--rise-time 100us --noise 0 -o '{}'", spec, slow)).status, 0);
  const auto s = measure_json(sharp);
  EXPECT_FALSE(s.contains("rise_time_s")) << s.dump();
  ASSERT_TRUE(s.contains("rise_time_unresolved")) << s.dump();
  EXPECT_EQ(s["rise_time_unresolved"]["edges"], s["count"]);
  EXPECT_DOUBLE_EQ(s["rise_time_unresolved"]["bound_s"].get<double>(), 20e-6);
  EXPECT_EQ(s["fall_time_unresolved"]["edges"], s["count"]);
  const auto text = run_servoscope(fmt::format("measure '{}'", sharp));
  EXPECT_NE(text.out.find("  rise     ≤ 20 µs, one sample: not resolved (10 edges)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("  fall     ≤ 20 µs, one sample: not resolved (10 edges)"), std::string::npos) << text.out;
  const std::string html = (temp_dir() / "trust-sharp.html").string();
  run_servoscope(fmt::format("check '{}' --spec '{}' --html '{}'", sharp, spec, html));
  EXPECT_NE(read_file(html).find("≤ 20 µs, one sample: not resolved"), std::string::npos);
  const auto w = measure_json(slow);
  EXPECT_FALSE(w.contains("rise_time_unresolved")) << w.dump();
  EXPECT_NEAR(w["rise_time_s"]["mean"].get<double>(), 100e-6, 5e-6);
  EXPECT_NEAR(w["fall_time_s"]["mean"].get<double>(), 100e-6, 5e-6);
}
