#include <gtest/gtest.h>

#include "servoscope/base/time.hpp"
#include "servoscope/base/units.hpp"

using namespace servoscope;

TEST(Timescale, ParsesEveryMagnitudeAndUnit) {
  EXPECT_EQ(parse_timescale("1", "s")->fs_per_tick, 1'000'000'000'000'000);
  EXPECT_EQ(parse_timescale("100", "ps")->fs_per_tick, 100'000);
  EXPECT_EQ(parse_timescale("10", "ns")->fs_per_tick, 10'000'000);
  EXPECT_EQ(parse_timescale("1", "fs")->fs_per_tick, 1);
  EXPECT_EQ(parse_timescale("100", "s")->fs_per_tick, 100'000'000'000'000'000);
  EXPECT_FALSE(parse_timescale("2", "ns"));
  EXPECT_FALSE(parse_timescale("1", "min"));
  EXPECT_FALSE(parse_timescale("", "ns"));
}

TEST(Timescale, PrintsAsVcdWritesIt) {
  EXPECT_EQ(parse_timescale("10", "ns")->to_string(), "10 ns");
  EXPECT_EQ(parse_timescale("100", "ps")->to_string(), "100 ps");
  EXPECT_EQ(parse_timescale("1", "s")->to_string(), "1 s");
}

TEST(Timescale, ThresholdsAreExactInTicks) {
  Timescale ts{10'000'000};  // 10 ns
  // 2.02 ms = 202000 ticks exactly
  EXPECT_EQ(ts.floor_ticks(femtos_from_seconds(2.02e-3)), 202000);
  EXPECT_EQ(ts.ceil_ticks(femtos_from_seconds(2.02e-3)), 202000);
  // 15 ns is 1.5 ticks
  EXPECT_EQ(ts.floor_ticks(15'000'000), 1);
  EXPECT_EQ(ts.ceil_ticks(15'000'000), 2);
  Timescale us{1'000'000'000};
  EXPECT_EQ(us.floor_ticks(femtos_from_seconds(0.98e-3)), 980);
}

TEST(Format, DurationPicksUnitAndKeepsTickDigits) {
  EXPECT_EQ(format_duration(2.503e-3, 1e-8), "2.503 ms");
  EXPECT_EQ(format_duration(2.50312e-3, 1e-8), "2.50312 ms");
  EXPECT_EQ(format_duration(18e-6, 1e-7), "18.000 µs");
  EXPECT_EQ(format_duration(1.5, 1e-6), "1.500 s");
  EXPECT_EQ(format_duration(999.93e-6, 1e-8), "999.930 µs");
}

TEST(Format, InstantHasFixedDigitsForTheResolution) {
  EXPECT_EQ(format_instant(1.90003, 1e-6), "1.900030 s");
  EXPECT_EQ(format_instant(0.52002, 1e-8), "0.52002000 s");
}

// One parser for every duration: the command line, schedules, CSV units.
TEST(Units, DurationsInEveryUnitSpellingAreExact) {
  EXPECT_EQ(*parse_duration("50us"), 50'000'000'000);
  EXPECT_EQ(*parse_duration("50 \xC2\xB5s"), 50'000'000'000);  // U+00B5 micro sign
  EXPECT_EQ(*parse_duration("50\xCE\xBCs"), 50'000'000'000);   // U+03BC Greek mu
  EXPECT_EQ(*parse_duration("0.05 ms"), 50'000'000'000);
  EXPECT_EQ(*parse_duration("2e-5"), 20'000'000'000);            // seconds when no unit
  EXPECT_EQ(*parse_duration("1.5ms"), 1'500'000'000'000);
  EXPECT_EQ(*parse_duration("62.5 ns"), 62'500'000);
  EXPECT_EQ(*parse_duration("0.1 ms"), 100'000'000'000);         // exact, not 0.1 × 1e-3 in doubles
  EXPECT_EQ(*parse_duration("9000 s"), 9'000'000'000'000'000'000);
  EXPECT_EQ(*parse_duration("5 min"), 300'000'000'000'000'000);
  for (const char* bad : {"", "ms", "-1ms", "5 mins", "nan", "inf", "1e400", "10000s", "1.5.3ms", "5 m s"})
    EXPECT_FALSE(parse_duration(bad)) << bad;
}

// An instant printed with its unit: signed, exact, the unit required.
TEST(Units, TimesWithTheirUnit) {
  EXPECT_EQ(*parse_time_with_unit("0 ns"), 0);
  EXPECT_EQ(*parse_time_with_unit("-1.25 us"), -1'250'000'000);
  EXPECT_EQ(*parse_time_with_unit("20.5ms"), 20'500'000'000'000);
  EXPECT_EQ(*parse_time_with_unit(" 3 s "), 3'000'000'000'000'000);
  for (const char* bad : {"", "12", "-3", "ns", "1 h", "1e400 s", "10000 s", "1 n s"})
    EXPECT_FALSE(parse_time_with_unit(bad)) << bad;
}

TEST(Units, TimeUnitsAndFrequencies) {
  EXPECT_EQ(*time_unit_femtos("ps"), 1000);
  EXPECT_EQ(*time_unit_femtos("Seconds"), 1'000'000'000'000'000);
  EXPECT_EQ(*time_unit_femtos("\xCE\xBCs"), *time_unit_femtos("us"));
  EXPECT_EQ(*time_unit_femtos("min"), 60'000'000'000'000'000);
  EXPECT_EQ(*time_unit_femtos("usec"), 1'000'000'000);
  EXPECT_FALSE(time_unit_femtos("h"));
  EXPECT_DOUBLE_EQ(*parse_frequency("16MHz"), 16e6);
  EXPECT_DOUBLE_EQ(*parse_frequency("8 MHz"), 8e6);
  EXPECT_DOUBLE_EQ(*parse_frequency("16e6"), 16e6);
  EXPECT_FALSE(parse_frequency("0"));
  EXPECT_FALSE(parse_frequency("16 MHzz"));
}
