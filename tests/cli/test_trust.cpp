// A verdict you can bet a robot on: captures that would have given a
// confident wrong answer, each built in the layout of the instrument
// concerned, must fail or say why the figures cannot be trusted.
#include <gtest/gtest.h>

#include <fmt/format.h>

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
