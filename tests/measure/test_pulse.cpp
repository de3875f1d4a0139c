#include <gtest/gtest.h>

#include <fmt/format.h>

#include <random>

#include "servoscope/measure/pulse.hpp"

using namespace servoscope;

namespace {
struct Collect final : PulseSink {
  std::vector<Pulse> pulses;
  void on_pulse(const Pulse& p) override { pulses.push_back(p); }
};
Value lv(int v) { return v < 0 ? Value{0, false} : Value{static_cast<std::uint64_t>(v), true}; }

std::string run(Polarity pol, std::vector<std::pair<Tick, int>> levels) {
  Collect c;
  PulseDetector d(pol, c);
  std::uint32_t line = 1;
  for (auto [t, v] : levels) d.level(t, lv(v), line++);
  d.finish();
  std::string s;
  for (auto& p : c.pulses) s += fmt::format("[{} {} {}]", p.rise, p.fall, p.period);
  return s;
}
}  // namespace

TEST(PulseDetector, WidthAndPeriodFromEdges) {
  EXPECT_EQ(run(Polarity::high, {{0, 0}, {10, 1}, {15, 0}, {30, 1}, {36, 0}, {50, 1}}), "[10 15 20][30 36 20]");
}

TEST(PulseDetector, RepeatedValuesAreNotEdges) {
  EXPECT_EQ(run(Polarity::high, {{0, 0}, {10, 1}, {11, 1}, {15, 0}, {16, 0}, {30, 1}, {36, 0}}), "[10 15 20][30 36 -1]");
}

TEST(PulseDetector, LowPolarityMeasuresLowPulses) {
  EXPECT_EQ(run(Polarity::low, {{0, 1}, {10, 0}, {15, 1}, {30, 0}, {36, 1}}), "[10 15 20][30 36 -1]");
}

TEST(PulseDetector, UnknownLevelsBreakTheTrain) {
  // starts at x then 1: that rise is no edge; x inside a pulse drops it
  EXPECT_EQ(run(Polarity::high, {{0, -1}, {5, 1}, {8, 0}, {10, 1}, {15, 0}, {30, 1}, {32, -1}, {40, 0}, {50, 1}, {55, 0}}),
            "[10 15 20][50 55 -1]");
}

TEST(PulseDetector, LeadingHighAndTrailingRiseMakeNoPulse) {
  EXPECT_EQ(run(Polarity::high, {{0, 1}, {5, 0}, {10, 1}, {12, 0}, {20, 1}}), "[10 12 10]");
}

// Property: for random square waves, the detector recovers exactly the
// widths and periods that were generated.
TEST(PulseDetector, RecoversRandomTrainsExactly) {
  std::mt19937_64 rng(1234);
  for (int round = 0; round < 200; ++round) {
    std::uniform_int_distribution<Tick> w(1, 1000), gap(1, 1000);
    std::vector<std::pair<Tick, int>> levels{{0, 0}};
    std::vector<std::pair<Tick, Tick>> truth;
    Tick t = gap(rng);
    int n = static_cast<int>(rng() % 50) + 1;
    for (int i = 0; i < n; ++i) {
      Tick width = w(rng);
      levels.push_back({t, 1});
      levels.push_back({t + width, 0});
      truth.push_back({t, width});
      t += width + gap(rng);
    }
    Collect c;
    PulseDetector d(Polarity::high, c);
    for (auto [tt, v] : levels) d.level(tt, lv(v), 0);
    d.finish();
    ASSERT_EQ(c.pulses.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(c.pulses[i].rise, truth[i].first);
      EXPECT_EQ(c.pulses[i].width(), truth[i].second);
      EXPECT_EQ(c.pulses[i].period, i + 1 < truth.size() ? truth[i + 1].first - truth[i].first : -1);
    }
  }
}

TEST(DurationStats, MinMeanMaxStddev) {
  DurationStats s;
  for (Tick d : {2, 4, 4, 4, 5, 5, 7, 9}) s.add(d);
  EXPECT_EQ(s.count(), 8u);
  EXPECT_EQ(s.min(), 2);
  EXPECT_EQ(s.max(), 9);
  EXPECT_DOUBLE_EQ(s.mean(), 5.0);
  EXPECT_DOUBLE_EQ(s.stddev(), 2.0);  // population
}
