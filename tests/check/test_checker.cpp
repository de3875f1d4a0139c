#include <gtest/gtest.h>

#include <random>

#include "servoscope/check/checker.hpp"
#include "servoscope/check/spec.hpp"
#include "support.hpp"

using namespace servoscope;

namespace {

const Timescale kUs{1'000'000'000};  // ticks of 1 µs

Spec hobby() { return load_spec(test::source_path("specs/hobby-servo-180.toml")); }

struct Train {
  Spec spec = hobby();
  ViolationLog log{0};
  std::vector<Pulse> pulses;
  Tick t = 0;
  // A pulse of `width` µs starting now, then `period` µs to the next rise.
  Train& add(Tick width, Tick period = 20000) {
    pulses.push_back({t, t + width, period, static_cast<std::uint32_t>(pulses.size() + 1), 0});
    t += period;
    return *this;
  }
  Train& gap(Tick us) {
    t += us;
    return *this;
  }
  ViolationLog& check(Tick end = -1) {
    // the period of each pulse runs to the next one's rise
    for (std::size_t i = 0; i < pulses.size(); ++i)
      pulses[i].period = i + 1 < pulses.size() ? pulses[i + 1].rise - pulses[i].rise : -1;
    Checker c(spec, kUs, log);
    c.begin(0);
    for (auto& p : pulses) c.on_pulse(p);
    c.end(end >= 0 ? end : (pulses.empty() ? 0 : pulses.back().fall));
    return log;
  }
};

}  // namespace

TEST(Checker, PulseWidthLimitsAreInclusiveWithTolerance) {
  Train tr;
  tr.add(980).add(979).add(2020).add(2021).add(1500);
  auto& log = tr.check();
  ASSERT_EQ(log.count(Rule::pulse_width), 2u);
  EXPECT_EQ(log.kept()[0].measured, 979);
  EXPECT_EQ(log.kept()[0].relation, '<');
  EXPECT_EQ(log.kept()[0].limit, femtos_from_seconds(0.98e-3));
  EXPECT_EQ(log.kept()[1].measured, 2021);
  EXPECT_EQ(log.kept()[1].at, 60000);
  EXPECT_EQ(log.kept()[1].line, 4u);
}

TEST(Checker, PeriodOutsideLimits) {
  Train tr;
  tr.add(1500, 18000).add(1500, 17999).add(1500, 22001).add(1500, 22000).add(1500);
  auto& log = tr.check();
  ASSERT_EQ(log.count(Rule::period), 2u);
  EXPECT_EQ(log.kept()[0].measured, 17999);
  EXPECT_EQ(log.kept()[1].measured, 22001);
  EXPECT_EQ(log.count(Rule::frame_gap), 0u);
}

TEST(Checker, RuntPulseBreaksPeriodAndWidth) {
  Train tr;
  tr.add(1500, 20000).add(1500, 5000).add(50, 15000).add(1500);
  auto& log = tr.check();
  EXPECT_EQ(log.count(Rule::period), 2u);
  EXPECT_EQ(log.count(Rule::pulse_width), 1u);
}

TEST(Checker, FrameGapIsNotAlsoAPeriodViolation) {
  Train tr;
  tr.add(1500).add(1500, 60001).add(1500, 60000).add(1500);
  auto& log = tr.check();
  EXPECT_EQ(log.count(Rule::frame_gap), 1u);
  EXPECT_EQ(log.kept()[0].rule, Rule::frame_gap);
  EXPECT_EQ(log.kept()[0].at, 20000);
  EXPECT_EQ(log.kept()[0].measured, 60001);
  EXPECT_EQ(log.count(Rule::period), 1u);  // 60 ms: no gap, but a bad period
}

TEST(Checker, GapsAtStartAndEndOfCapture) {
  Train tr;
  tr.gap(70000).add(1500).add(1500);
  auto& log = tr.check(20000 + 70000 + 1500 + 61000);
  ASSERT_EQ(log.count(Rule::frame_gap), 2u);
  EXPECT_EQ(log.kept()[0].at, 0);
  EXPECT_EQ(log.kept()[0].measured, 70000);
  EXPECT_EQ(log.kept()[1].at, 90000);
}

TEST(Checker, EndDwellOneViolationPerRun) {
  Train tr;
  // 2° zone = 11.111 µs: 1011 µs is in the low zone, 1012 is not
  for (int i = 0; i < 50; ++i) tr.add(1011);  // 1.0 s exactly: allowed
  tr.add(1500);
  for (int i = 0; i < 51; ++i) tr.add(2000);  // 1.02 s at the high end
  tr.add(1500);
  for (int i = 0; i < 60; ++i) tr.add(i % 2 ? 1000 : 2000);  // alternating ends: runs of one pulse
  auto& log = tr.check();
  ASSERT_EQ(log.count(Rule::end_dwell), 1u);
  EXPECT_EQ(log.kept()[0].at, 51 * 20000);
  EXPECT_EQ(log.kept()[0].measured, 51 * 20000);
}

TEST(Checker, EndDwellRunEndsAtTheLastFallWhenTheSignalStops) {
  Train tr;
  for (int i = 0; i < 50; ++i) tr.add(1000);
  auto& log = tr.check();  // run: 0 → 49×20 ms + 1 ms = 0.981 s
  EXPECT_EQ(log.count(Rule::end_dwell), 0u);
  Train tr2;
  for (int i = 0; i < 51; ++i) tr2.add(1000);
  EXPECT_EQ(tr2.check().count(Rule::end_dwell), 1u);  // 1.001 s
}

// Property: for random trains, the checker's counts equal a direct reading
// of the rules applied to each pulse.
TEST(Checker, CountsMatchTheRulesOnRandomTrains) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<Tick> width(900, 2100), period(17000, 23000);
  for (int round = 0; round < 300; ++round) {
    Train tr;
    tr.spec.has_end_dwell = false;
    std::uint64_t expect_w = 0, expect_p = 0;
    const int n = 2 + static_cast<int>(rng() % 100);
    std::vector<Tick> periods;
    for (int i = 0; i < n; ++i) {
      Tick w = width(rng), p = period(rng);
      tr.add(w, p);
      expect_w += (w < 980 || w > 2020);
      if (i + 1 < n) expect_p += (p < 18000 || p > 22000);
    }
    auto& log = tr.check();
    ASSERT_EQ(log.count(Rule::pulse_width), expect_w);
    ASSERT_EQ(log.count(Rule::period), expect_p);
    ASSERT_EQ(log.count(Rule::frame_gap), 0u);
  }
}

TEST(ViolationLog, CountsAllKeepsTheFirstOfEachRule) {
  ViolationLog log(3);
  for (int i = 0; i < 10; ++i) log.add({Rule::period, i, 0, 0, '>', 0});
  log.add({Rule::frame_gap, 11, 0, 0, '>', 0});
  EXPECT_EQ(log.count(Rule::period), 10u);
  ASSERT_EQ(log.kept().size(), 4u);
  EXPECT_EQ(log.kept()[3].rule, Rule::frame_gap);  // not hidden by the flood of period violations
  EXPECT_EQ(log.total(), 11u);
  EXPECT_FALSE(log.complete());
}
