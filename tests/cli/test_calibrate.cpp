// servoscope calibrate on a bench capture whose servo is known: the test
// draws the servo itself — a dead time, a rate limit, a pulse map with its
// own gain and offset, a potentiometer at 0.5 V → 0°, 2.5 V → 180°, noise —
// and calibrate must find those figures from the capture alone. Two
// captures: a VCD with the pot as a real variable (as sigrok writes an
// analog channel), and a scope CSV with the pot on CH2, sampled at 20 µs.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "support.hpp"

using namespace servoscope::test;

namespace {

struct TrueServo {
  double dead_s, speed_deg_s, gain, offset_deg;
};

// A deterministic noise in [-1, 1] (an LCG: the same capture on every run).
struct Noise {
  std::uint64_t s = 12345;
  double operator()() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / static_cast<double>(1ull << 53) * 2 - 1;
  }
};

struct Bench {
  std::vector<std::pair<double, double>> pulses;   // rise, fall (s)
  std::vector<std::pair<double, double>> commands;  // fall of a new command's first pulse, degrees
  double end = 0;
};

// 1–2 ms for 0–180°, a frame of 20.0013 ms (not locked to a sample clock)
Bench schedule(const std::vector<std::pair<double, double>>& steps) {
  Bench b;
  double t = 0;
  for (auto [deg, dur] : steps)
    for (int i = 0; i < static_cast<int>(std::lround(dur / 0.020)); ++i) {
      const double w = (1000 + deg / 180 * 1000) * 1e-6;
      b.pulses.emplace_back(t, t + w);
      if (i == 0) b.commands.emplace_back(t + w, deg);
      t += 0.0200013;
    }
  b.end = t;
  return b;
}

// The servo's angle over time at `dt` steps: the command after the dead
// time, gain · command + offset, approached at the rate limit.
template <class F>
void drive(const Bench& b, const TrueServo& s, double dt, F&& at) {
  double theta = s.gain * b.commands[0].second + s.offset_deg, target = theta;
  std::size_t k = 0;
  for (long i = 0; i * dt < b.end; ++i) {
    const double t = static_cast<double>(i) * dt;
    while (k < b.commands.size() && b.commands[k].first + s.dead_s <= t) target = s.gain * b.commands[k++].second + s.offset_deg;
    const double step = s.speed_deg_s * dt;
    theta = std::fabs(target - theta) <= step ? target : theta + (target > theta ? step : -step);
    at(t, theta);
  }
}

const std::vector<std::pair<double, double>> kSteps = {{90, 0.6}, {40, 0.6}, {140, 0.7}, {100, 0.5}, {20, 0.8}, {90, 0.6}};

std::string bench_vcd(const TrueServo& s) {
  const Bench b = schedule(kSteps);
  std::vector<std::pair<long, std::string>> ev;  // µs, line
  for (auto [r, f] : b.pulses) {
    ev.emplace_back(std::lround(r * 1e6), "1!");
    ev.emplace_back(std::lround(f * 1e6), "0!");
  }
  Noise noise;
  long n = 0;
  // the servo simulated at 0.1 ms, the pot sampled at 1 kHz
  drive(b, s, 1e-4, [&](double t, double theta) {
    if (n++ % 10 == 0) ev.emplace_back(std::lround(t * 1e6), fmt::format("r{:.6f} \"", 0.5 + (theta + 0.1 * noise()) / 90));
  });
  std::stable_sort(ev.begin(), ev.end(), [](auto& a, auto& c) { return a.first < c.first; });
  std::string out = "$timescale 1us $end\n$scope module bench $end\n$var wire 1 ! servo $end\n$var real 64 \" pot $end\n"
                    "$upscope $end\n$enddefinitions $end\n";
  long last = -1;
  for (auto& [t, l] : ev) {
    if (t != last) out += fmt::format("#{}\n", t);
    last = t;
    out += l + "\n";
  }
  out += fmt::format("#{}\n", std::lround(b.end * 1e6));
  return out;
}

std::string bench_csv(const TrueServo& s) {
  const Bench b = schedule(kSteps);
  Noise noise;
  std::string out = "time,CH1,CH2\n";
  std::size_t p = 0;
  drive(b, s, 20e-6, [&](double t, double theta) {
    while (p < b.pulses.size() && b.pulses[p].second < t) ++p;
    const bool high = p < b.pulses.size() && b.pulses[p].first <= t && t < b.pulses[p].second;
    out += fmt::format("{:.6f},{:.3f},{:.4f}\n", t, (high ? 5.0 : 0.0) + 0.02 * noise(), 0.5 + theta / 90 + 0.004 * noise());
  });
  return out;
}

nlohmann::json calibrate(const std::string& args, int want = 0) {
  auto r = run_servoscope("calibrate " + args + " --json -");
  EXPECT_EQ(r.status, want) << r.err;
  return nlohmann::json::parse(r.out);
}

void expect_found(const nlohmann::json& j, const TrueServo& s, double dead_tol_s) {
  ASSERT_TRUE(j["fitted"].get<bool>()) << j.dump(1);
  const auto& f = j["fit"];
  EXPECT_NEAR(f["gain"].get<double>(), s.gain, 0.003);
  EXPECT_NEAR(f["offset_deg"].get<double>(), s.offset_deg, 0.3);
  EXPECT_NEAR(f["speed_deg_s"].get<double>(), s.speed_deg_s, 0.01 * s.speed_deg_s);
  EXPECT_NEAR(f["dead_time_s"].get<double>(), s.dead_s, dead_tol_s);
  EXPECT_EQ(f["dead_steps"], 5);
  EXPECT_EQ(f["speed_steps"], 5);  // every step here is 20° or more
  // the table in the spec's own terms: the map's two points, s/60°
  EXPECT_NEAR(j["table"]["angle_deg"][0].get<double>(), s.offset_deg, 0.5);
  EXPECT_NEAR(j["table"]["angle_deg"][1].get<double>(), s.gain * 180 + s.offset_deg, 0.8);
  EXPECT_NEAR(j["table"]["s_per_60deg"].get<double>(), 60 / s.speed_deg_s, 0.002);
  // the horn model with the fitted table follows the servo within its noise
  EXPECT_LT(j["table_model"]["rms_deg"].get<double>(), 0.5);
}

}  // namespace

TEST(Calibrate, FindsTheServoFromARealVariable) {
  const TrueServo s{0.015, 400, 0.95, 3.0};
  const std::string f = write_file("calibrate/bench.vcd", bench_vcd(s));
  const auto j = calibrate(fmt::format("'{}' --signal servo --feedback pot --feedback-map 0.5V:0,2.5V:180", f));
  expect_found(j, s, 0.0005);
  EXPECT_EQ(j["feedback"]["signal"], "bench.pot");
  EXPECT_NE(j["note"].get<std::string>().find("not the maker's figures"), std::string::npos);
}

TEST(Calibrate, FindsTheServoFromAScopeChannel) {
  const TrueServo s{0.012, 300, 1.02, -2.0};
  const std::string f = write_file("calibrate/bench.csv", bench_csv(s));
  const auto j = calibrate(fmt::format("'{}' --signal CH1 --feedback CH2 --feedback-map 0.5V:0,2.5V:180 --spec '{}'", f,
                                       source_path("specs/sg90.toml")));
  expect_found(j, s, 0.0005);
  EXPECT_EQ(j["feedback"]["samples"].get<std::uint64_t>(), j["feedback"]["samples"].get<std::uint64_t>());
  // the SG90 table as shipped (0.1 s/60°, no dead time, 1:1 map) against this
  // servo: its model runs ahead of it, and says how far
  const auto& spec = j["spec_model"];
  EXPECT_EQ(spec["speed_deg_s"], 600);
  EXPECT_EQ(spec["dead_time_s"], 0);
  EXPECT_GT(spec["rms_deg"].get<double>(), 5 * j["table_model"]["rms_deg"].get<double>());
  // and the text prints a table a spec takes
  auto r = run_servoscope(fmt::format("calibrate '{}' --signal CH1 --feedback CH2 --feedback-map 0.5V:0,2.5V:180", f));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("[servo]\npulse_us = [1000, 2000]\nangle_deg = [-2.0, 181.7]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("s_per_60deg = 0.200"), std::string::npos) << r.out;
}

// An AX-12A on its bus at 1 Mbaud, drawn byte by byte: a goal position
// written every 20 ms (and its status), and every 10 ms a READ of Present
// Position (36) with the servo's answer: where the test's servo is, in units
// of 300°/1023. The protocol's bytes are the e-Manual's (Protocol 1.0).
std::string bus_vcd(const TrueServo& s, const std::vector<std::pair<double, double>>& steps) {
  std::vector<std::pair<long, int>> edges;  // ns, level
  int level = 1;
  auto put = [&](long t, int l) {
    if (l != level) edges.emplace_back(t, l);
    level = l;
  };
  auto uart = [&](long t0, std::vector<int> bytes) {  // 1 µs bits: start, 8 data LSB first, stop
    int sum = 0;
    for (std::size_t i = 2; i < bytes.size(); ++i) sum += bytes[i];
    bytes.push_back(~sum & 0xFF);
    long t = t0;
    for (int b : bytes) {
      put(t, 0);
      for (int k = 0; k < 8; ++k) put(t + 1000 * (k + 1), (b >> k) & 1);
      put(t + 9000, 1);
      t += 10000;
    }
    return t;
  };
  const double unit = 300.0 / 1023;
  std::vector<std::pair<double, int>> goals;  // the write's end (s), units
  long t = 100'000;
  std::vector<std::tuple<long, int>> frames;
  for (auto [deg, dur] : steps)
    for (int i = 0; i < static_cast<int>(std::lround(dur / 0.020)); ++i) {
      frames.emplace_back(t, static_cast<int>(std::lround(deg / unit)));
      t += 20'000'000;
    }
  const long end = t;
  // the servo, simulated at 0.1 ms from the goal writes' ends
  double theta = s.gain * std::get<1>(frames[0]) * unit + s.offset_deg, target = theta;
  std::size_t k = 0;
  std::vector<double> angle;  // at every 0.1 ms
  for (long i = 0; i * 100'000 < end; ++i) {
    const double now = static_cast<double>(i) * 1e-4;
    while (k < frames.size() && (static_cast<double>(std::get<0>(frames[k])) + 90'000) * 1e-9 + s.dead_s <= now)
      target = s.gain * std::get<1>(frames[k++]) * unit + s.offset_deg;
    const double step = s.speed_deg_s * 1e-4;
    theta = std::fabs(target - theta) <= step ? target : theta + (target > theta ? step : -step);
    angle.push_back(theta);
  }
  for (auto [t0, goal] : frames) {
    long e = uart(t0, {0xFF, 0xFF, 1, 5, 3, 0x1E, goal & 0xFF, goal >> 8});  // WRITE Goal Position
    uart(e + 20'000, {0xFF, 0xFF, 1, 2, 0});                               // its status, 20 µs on
    for (long read : {t0 + 5'000'000, t0 + 15'000'000}) {                  // two READs of Present Position
      e = uart(read, {0xFF, 0xFF, 1, 4, 2, 0x24, 2});
      const int pos = static_cast<int>(std::lround(angle[static_cast<std::size_t>((e + 20'000) / 100'000)] / unit));
      uart(e + 20'000, {0xFF, 0xFF, 1, 4, 0, pos & 0xFF, pos >> 8});
    }
  }
  std::string out = "$timescale 1ns $end\n$scope module bus $end\n$var wire 1 ! DXL $end\n$upscope $end\n$enddefinitions $end\n#0\n1!\n";
  for (auto [at, l] : edges) out += fmt::format("#{}\n{}!\n", at, l);
  out += fmt::format("#{}\n", end);
  return out;
}

TEST(Calibrate, FindsAnAx12AFromItsPresentPosition) {
  const TrueServo s{0.008, 300, 1.0, -0.6};  // stops 0.6° short: the compliance margin's slack
  const std::string f = write_file("calibrate/bus.vcd", bus_vcd(s, {{150, 0.6}, {90, 0.6}, {220, 0.6}, {120, 0.6}, {180, 0.6}}));
  const auto j = calibrate(fmt::format("'{}' --signal DXL --feedback present-position --spec '{}'", f,
                                       source_path("specs/corridor-dynamixel.toml")));
  ASSERT_TRUE(j["fitted"].get<bool>()) << j.dump(1);
  EXPECT_EQ(j["bus"]["servo_id"], 1);
  EXPECT_EQ(j["bus"]["goal_writes"], 150);
  const auto& fit = j["fit"];
  EXPECT_NEAR(fit["gain"].get<double>(), 1.0, 0.005);
  EXPECT_NEAR(fit["offset_deg"].get<double>(), -0.6, 0.4);   // within a position unit (0.29°)
  EXPECT_NEAR(fit["speed_deg_s"].get<double>(), 300, 9);     // its answers 10 ms apart: 3 %
  EXPECT_NEAR(fit["dead_time_s"].get<double>(), 0.008, 0.003);
  EXPECT_NEAR(j["table"]["max_rpm"].get<double>(), 50, 1.5);  // 300°/s is 50 rpm
  // the spec's AX-12A (59 rpm, no dead time) runs ahead of this one
  EXPECT_GT(j["spec_model"]["rms_deg"].get<double>(), j["table_model"]["rms_deg"].get<double>());
  auto r = run_servoscope(fmt::format("calibrate '{}' --signal DXL --feedback CH2 --spec '{}'", f,
                                      source_path("specs/corridor-dynamixel.toml")));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give --feedback present-position"), std::string::npos) << r.err;
}

TEST(Calibrate, TooFewStepsIsSaidNotGuessed) {
  const TrueServo s{0.015, 400, 0.95, 3.0};
  std::string v = bench_vcd(s);
  // only the first 0.9 s: one step (90° → 40°), two settled holds
  v = v.substr(0, v.find("#900000\n"));
  const std::string f = write_file("calibrate/short.vcd", v + "#900000\n");
  const auto j = calibrate(fmt::format("'{}' --signal servo --feedback pot --feedback-map 0.5V:0,2.5V:180", f), 1);
  EXPECT_FALSE(j["fitted"].get<bool>());
  EXPECT_FALSE(j.contains("table"));
  auto r = run_servoscope(fmt::format("calibrate '{}' --signal servo --feedback pot --feedback-map 0.5V:0,2.5V:180", f));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("not fitted: 2 settled holds (3 needed: a line through two has no residual)."), std::string::npos) << r.out;
}

TEST(Calibrate, BadInputIsRefused) {
  const std::string f = write_file("calibrate/bench2.vcd", bench_vcd({0.015, 400, 0.95, 3.0}));
  auto r = run_servoscope(fmt::format("calibrate '{}' --signal servo --feedback nothing", f));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bench2.vcd: error:"), std::string::npos) << r.err;
  r = run_servoscope(fmt::format("calibrate '{}' --signal servo --feedback pot --feedback-map 0.5V:0,0.5V:180", f));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("two different voltages"), std::string::npos) << r.err;
  r = run_servoscope(fmt::format("calibrate '{}' --signal servo", f));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--feedback is required"), std::string::npos) << r.err;
  r = run_servoscope(fmt::format("calibrate '{}' --signal servo --feedback pot --spec '{}'", f,
                                 source_path("specs/hobby-servo-180.toml")));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("has no [servo] table"), std::string::npos) << r.err;
}

// A gap of 5 h holds the pot's value over 18 M bins of 1 ms, past the 16 Mi
// calibrate keeps: refused at the line of the value after it, before any
// bin is filled (filling them first took 5 s under the sanitizers), and at
// the capture's end too, where the fill used to stop short without a word.
TEST(Calibrate, AGapPastTheBinCeilingIsRefusedWhereItIs) {
  const std::string head =
      "$timescale 1us $end\n$scope module bench $end\n$var wire 1 ! servo $end\n$var real 64 \" pot $end\n"
      "$upscope $end\n$enddefinitions $end\n#0\n1!\nr1.5 \"\n#1500\n0!\n#20000\n1!\n#21500\n0!\n";
  const std::string args = " --signal servo --feedback pot --feedback-map 0.5V:0,2.5V:180";
  const std::string mid = write_file("calibrate/gap.vcd", head + "#18000000000\nr1.6 \"\n#18000020000\n");
  auto r = run_servoscope(fmt::format("calibrate '{}'", mid) + args);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("gap.vcd:17:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the feedback runs past 16777216 bins of 1.000 ms"), std::string::npos) << r.err;
  const std::string end = write_file("calibrate/gap-end.vcd", head + "#18000000000\n");
  r = run_servoscope(fmt::format("calibrate '{}'", end) + args);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("the feedback runs past 16777216 bins of 1.000 ms"), std::string::npos) << r.err;
}
