#include <gtest/gtest.h>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/check/spec.hpp"
#include "support.hpp"

using namespace servoscope;
namespace test = servoscope::test;

TEST(Spec, LoadsTheShippedHobbyServo) {
  Spec s = load_spec(test::source_path("specs/hobby-servo-180.toml"));
  EXPECT_EQ(s.name, "Generic hobby servo, 180°");
  EXPECT_EQ(s.pulse_min, 1'000'000'000'000);
  EXPECT_EQ(s.pulse_max, 2'000'000'000'000);
  EXPECT_EQ(s.tolerance, 20'000'000'000);
  EXPECT_TRUE(s.has_period);
  EXPECT_EQ(s.period_min, 18'000'000'000'000);
  EXPECT_EQ(s.period_max, 22'000'000'000'000);
  EXPECT_EQ(s.max_gap, 60'000'000'000'000);
  EXPECT_TRUE(s.has_end_dwell);
  EXPECT_EQ(s.max_dwell, 1'000'000'000'000'000);
  EXPECT_DOUBLE_EQ(s.angle_of(1.5e-3), 90.0);
  // 2° of 180° over 1 ms = 11.111 µs
  EXPECT_EQ(s.end_zone_width(), 11'111'111'111);
}

TEST(Spec, OnlyPulseIsRequired) {
  Spec s = load_spec(test::write_file("minimal.toml", "[pulse]\nmin_ms = 1\nmax_ms = 2\n"));
  EXPECT_FALSE(s.has_period);
  EXPECT_FALSE(s.has_gap);
  EXPECT_FALSE(s.has_end_dwell);
  EXPECT_EQ(s.tolerance, 0);
}

// [regression]: diff's limits, exact in µs, 2/5/1 µs when absent.
TEST(Spec, RegressionLimits) {
  const Spec d = load_spec(test::write_file("minimal.toml", "[pulse]\nmin_ms = 1\nmax_ms = 2\n"));
  EXPECT_EQ(d.max_mean_shift, 2'000'000'000);
  EXPECT_EQ(d.max_extreme_shift, 5'000'000'000);
  EXPECT_EQ(d.max_jitter_increase, 1'000'000'000);
  const Spec s = load_spec(test::write_file(
      "regression.toml", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[regression]\nmean_shift_us = 0.5\njitter_increase_us = 0\n"));
  EXPECT_EQ(s.max_mean_shift, 500'000'000);
  EXPECT_EQ(s.max_extreme_shift, 5'000'000'000);
  EXPECT_EQ(s.max_jitter_increase, 0);
}

struct SpecCase {
  const char* name;
  const char* text;
  const char* error;
};
class SpecBad : public ::testing::TestWithParam<SpecCase> {};

TEST_P(SpecBad, NamesTheLine) {
  std::string path = test::write_file(std::string("bad-") + GetParam().name + ".toml", GetParam().text);
  try {
    load_spec(path);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + GetParam().error);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SpecBad,
    ::testing::Values(
        SpecCase{"syntax", "[pulse]\nmin_ms = = 1\n", ":2:10: error: Error while parsing value: could not determine value type"},
        SpecCase{"type", "[pulse]\nmin_ms = \"one\"\nmax_ms = 2\n", ":2:10: error: pulse.min_ms must be a number"},
        SpecCase{"typo", "[pulse]\nmin_ms = 1\nmax_ms = 2\ntolerence_us = 5\n",
                 ":4:16: error: unknown key 'tolerence_us' in [pulse]; expected one of: min_ms, max_ms, tolerance_us, min_count"},
        SpecCase{"missing_pulse", "name = \"x\"\n", ": error: missing section [pulse]"},
        SpecCase{"missing_key", "[pulse]\nmin_ms = 1\n", ":1:1: error: [pulse] needs 'max_ms'"},
        SpecCase{"order", "[pulse]\nmin_ms = 2\nmax_ms = 1\n", ":3:10: error: pulse.max_ms must be greater than pulse.min_ms"},
        SpecCase{"negative", "[pulse]\nmin_ms = -1\nmax_ms = 1\n",
                 ":2:10: error: pulse.min_ms = -1 is out of range (must be > 0 and below 9000 s)"},
        SpecCase{"period_half", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[period]\nmin_ms = 18\n",
                 ":4:1: error: [period] needs both min_ms and max_ms"},
        SpecCase{"gap_short", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[period]\nmin_ms = 18\nmax_ms = 22\nmax_gap_ms = 20\n",
                 ":7:14: error: period.max_gap_ms must not be below period.max_ms"},
        SpecCase{"zone_big", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[end_angle]\nzone_deg = 90\nmax_dwell_s = 1\n",
                 ":5:12: error: end_angle.zone_deg must be ≥ 0 and less than half the angle range"},
        SpecCase{"unknown_section", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[motor]\nx = 1\n",
                 ":4:1: error: unknown key 'motor'; expected one of: name, description, manufacturer, pulse, period, angle, end_angle, para, evidence, regression, state, dynamixel, servo, displacement"},
        SpecCase{"servo_key", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[servo]\nx = 1\n",
                 ":5:5: error: unknown key 'x' in [servo]; expected one of: model, pulse_us, angle_deg, centre_us, centre_deg, deg_per_us, accept_us, stops_deg, s_per_60deg, rated_voltage, deadband_us, deadband_is, dead_time_ms, stall_current_a, start_deg, max_stall_ms, reach_tolerance_deg, max_buzz_ms"},
        SpecCase{"regression_key", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[regression]\njitter_us = 1\n",
                 ":5:13: error: unknown key 'jitter_us' in [regression]; expected one of: mean_shift_us, extreme_shift_us, jitter_increase_us, settling_increase_ms"},
        SpecCase{"regression_negative", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[regression]\nmean_shift_us = -1\n",
                 ":5:17: error: regression.mean_shift_us = -1 is out of range (must be ≥ 0 and below 9000 s)"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Spec, MissingFileIsAnError) {
  EXPECT_THROW(load_spec("/nonexistent/spec.toml"), InputError);
}

// The position map is the servo's, a spec key: the AX-12A's 0..1023 over
// 0..300° by default (a unit 0.2933°, ROBOTIS e-Manual), an MX-28's
// 0..4095 over 0..360° given (0.088° a unit: 180° is its centre, 2048).
TEST(Spec, ADynamixelsPositionMapIsItsOwn) {
  const char* states = "[[state]]\nid = 1\naction = \"ahead\"\nangle_deg = 180\n";
  const Spec ax = parse_spec(std::string("[dynamixel]\n") + states, "ax.toml");
  EXPECT_EQ(ax.dynamixel->positions.max, 1023);
  EXPECT_EQ(ax.dynamixel->ccw_limit, 1023);
  EXPECT_EQ(ax.state(1)->position, 614);  // 180 × 1023 / 300 = 613.8
  EXPECT_DOUBLE_EQ(ax.angle_max, 300);
  const Spec mx = parse_spec(std::string("[dynamixel]\nposition_max = 4095\nposition_max_deg = 360\n") + states, "mx.toml");
  EXPECT_EQ(mx.dynamixel->ccw_limit, 4095);  // the limits default to the whole range
  EXPECT_EQ(mx.state(1)->position, 2048);    // 180 × 4095 / 360 = 2047.5
  EXPECT_NEAR(mx.dynamixel->positions.degrees(1), 0.0879, 1e-4);
  EXPECT_DOUBLE_EQ(mx.angle_max, 360);
  // beyond the map: the AX-12A's 300° do not hold 330°, nor its 1023 units 2000
  EXPECT_THROW(parse_spec("[dynamixel]\n[[state]]\nid = 1\naction = \"a\"\nangle_deg = 330\n", "ax.toml"), InputError);
  EXPECT_THROW(parse_spec("[dynamixel]\nccw_limit = 2000\n", "ax.toml"), InputError);
  EXPECT_NO_THROW(parse_spec("[dynamixel]\nposition_max = 4095\nccw_limit = 2000\n", "mx.toml"));
  EXPECT_THROW(parse_spec("[dynamixel]\nposition_max_deg = 400\n", "mx.toml"), InputError);
}
