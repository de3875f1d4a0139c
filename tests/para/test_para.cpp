// The Para-analyzer: the shared C header, checked against the reference
// table over the whole unit square, and the seed's errata demonstrated.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "servoscope/para/para.hpp"
#include "para/reference_table.hpp"

using namespace servoscope::para;
using servoscope::test::conditions;
using servoscope::test::reference_state;

namespace {

const pa_control kDefault = PA_CONTROL_DEFAULT;

}  // namespace

// Every region's condition is checked on its own at each point: every point
// lies in at least one region; a quasi-state never overlaps an extreme one;
// two quasi-states overlap only on the lines Gc = 0 or Gct = 0, which the
// table gives to both neighbours (0 ≤ Gc and Gc ≤ 0); and wherever regions
// overlap, the state is the first in the table's order.
TEST(ParaAnalyzer, EveryPointOfTheUnitSquareGetsExactlyOneState) {
  int shared = 0;
  for (const pa_control& c : {kDefault, pa_control{550, -550, 550, -550}, pa_control{700, -700, 700, -700},
                              pa_control{600, -300, 400, -200}})
    for (int mu = 0; mu <= 1000; ++mu)
      for (int la = 0; la <= 1000; ++la) {
        const auto holds = conditions(mu, la, c);
        int extremes = 0, quasi = 0, first = 0;
        for (int s = 1; s <= 12; ++s) {
          if (!holds[static_cast<std::size_t>(s)]) continue;
          (s <= 4 ? extremes : quasi) += 1;
          if (!first) first = s;
        }
        ASSERT_TRUE(extremes + quasi >= 1) << "no region holds at " << mu << "," << la;
        const bool on_axis = mu - la == 0 || mu + la - 1000 == 0;
        ASSERT_TRUE(quasi <= 1 || on_axis) << "two quasi-state regions overlap at " << mu << "," << la;
        shared += quasi > 1;
        ASSERT_TRUE(extremes == 0 || quasi == 0) << "a quasi-state overlaps an extreme at " << mu << "," << la;
        const int s = state_of(mu, la, c);
        ASSERT_EQ(s, first) << mu << "," << la;
        ASSERT_TRUE(holds[static_cast<std::size_t>(s)]);
      }
  EXPECT_GT(shared, 0);  // the shared boundaries are there, and the rule was exercised
}

TEST(ParaAnalyzer, MatchesTheReferenceTableForManyControlValues) {
  const pa_control controls[] = {{500, -500, 500, -500}, {550, -550, 550, -550}, {700, -700, 700, -700},
                                 {600, -300, 400, -200}, {1, -1, 1, -1}, {999, -999, 999, -999}};
  for (auto& c : controls)
    for (int mu = 0; mu <= 1000; mu += 1)
      for (int la = 0; la <= 1000; la += 3) ASSERT_EQ(state_of(mu, la, c), reference_state(mu, la, c)) << mu << "," << la;
}

TEST(ParaAnalyzer, RegionsSitWhereTheTableSays) {
  EXPECT_EQ(state_of(1000, 0, kDefault), 1);    // all favourable: true
  EXPECT_EQ(state_of(0, 1000, kDefault), 2);    // all unfavourable: false
  EXPECT_EQ(state_of(1000, 1000, kDefault), 3);  // both: inconsistent
  EXPECT_EQ(state_of(0, 0, kDefault), 4);       // neither: paracomplete
  EXPECT_EQ(state_of(1000, 500, kDefault), 1);  // certainty beats contradiction where they meet
  EXPECT_EQ(state_of(700, 400, kDefault), 5);   // Gc .3, Gct .1
  EXPECT_EQ(state_of(650, 750, kDefault), 12);  // Gc -.1, Gct .4
  EXPECT_EQ(state_of(500, 500, kDefault), 5);   // the centre: Gc = Gct = 0, the first quadrant state
  EXPECT_EQ(state_of(70, 570, kDefault), 2);    // exactly -0.5: F (a double says 0.07 - 0.57 > -0.5)
}

TEST(ParaAnalyzer, SeedChainLeavesThe1777PointsOfTheErrata) {
  GridCounts seed = grid(10, kDefault, Chain::seed);
  EXPECT_EQ(seed.points, 10201u);
  EXPECT_EQ(seed.states[0], 1777u);
  EXPECT_EQ(seed.states[10], 0u);  // conditions that can never hold
  EXPECT_EQ(seed.states[11], 0u);
  EXPECT_EQ(seed.states[12], 0u);
  GridCounts canonical = grid(10, kDefault, Chain::canonical);
  EXPECT_EQ(canonical.states[0], 0u);
  // the points the seed misses are exactly states 10, 11 and 12
  EXPECT_EQ(canonical.states[10] + canonical.states[11] + canonical.states[12], 1777u);
  for (int s = 1; s <= 9; ++s) EXPECT_EQ(seed.states[static_cast<std::size_t>(s)], canonical.states[static_cast<std::size_t>(s)]);
}

TEST(ParaAnalyzer, DoublesDisagreeWithExactArithmeticOn64GridPoints) {
  // the canonical chain in double, as ports of the seed's code compute it
  auto in_double = [](double mu, double la) {
    const double gc = mu - la, gct = mu + la - 1, agc = std::fabs(gc), agct = std::fabs(gct);
    if (gc >= 0.5) return 1;
    if (gc <= -0.5) return 2;
    if (gct >= 0.5) return 3;
    if (gct <= -0.5) return 4;
    if (gc >= 0 && gc < 0.5) {
      if (gct >= 0 && gct < 0.5) return gc >= gct ? 5 : 6;
      if (gct > -0.5 && gct <= 0) return gc >= agct ? 7 : 8;
    }
    if (gc > -0.5 && gc <= 0) {
      if (gct > -0.5 && gct <= 0) return agc >= agct ? 9 : 10;
      if (gct >= 0 && gct < 0.5) return agc >= gct ? 11 : 12;
    }
    return 0;
  };
  int differ = 0;
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j) differ += in_double(i / 100.0, j / 100.0) != state_of(i * 10, j * 10, kDefault);
  EXPECT_EQ(differ, 64);
}

TEST(ParaAnalyzer, ContinuousValuesOfTheAnalysisNode) {
  Evaluation e = evaluate(1000, 0, kDefault);
  EXPECT_DOUBLE_EQ(e.real_certainty, 1.0);
  EXPECT_DOUBLE_EQ(e.resultant_evidence, 1.0);
  Evaluation m = evaluate(500, 500, kDefault);
  EXPECT_DOUBLE_EQ(m.real_certainty, 0.0);
  EXPECT_DOUBLE_EQ(m.resultant_evidence, 0.5);
  Evaluation f = evaluate(0, 1000, kDefault);
  EXPECT_DOUBLE_EQ(f.real_certainty, -1.0);
  Evaluation q = evaluate(800, 400, kDefault);  // Gc .4, Gct .2
  EXPECT_NEAR(q.real_certainty, 1.0 - std::hypot(0.6, 0.2), 1e-12);
  EXPECT_NEAR(q.interval, 0.8, 1e-12);
}

TEST(ParaAnalyzer, ExactDecimalParsing) {
  EXPECT_EQ(parse_permille("0.57"), 570);
  EXPECT_EQ(parse_permille("1"), 1000);
  EXPECT_EQ(parse_permille("-0.5"), -500);
  EXPECT_EQ(parse_permille(".25"), 250);
  EXPECT_EQ(parse_permille("0.1250"), 125);
  EXPECT_FALSE(parse_permille("0.1234"));
  EXPECT_FALSE(parse_permille("abc"));
  EXPECT_FALSE(parse_permille("1e-3"));
  EXPECT_FALSE(parse_permille(""));
  EXPECT_EQ(format_permille(570), "0.57");
  EXPECT_EQ(format_permille(-500), "-0.5");
  EXPECT_EQ(format_permille(1000), "1");
}

TEST(ParaAnalyzer, NormalisesDistancesExactly) {
  EXPECT_EQ(pa_normalise(20, 20, 400), 0);
  EXPECT_EQ(pa_normalise(10, 20, 400), 0);
  EXPECT_EQ(pa_normalise(400, 20, 400), 1000);
  EXPECT_EQ(pa_normalise(210, 20, 400), 500);
  EXPECT_EQ(pa_normalise(21, 20, 400), 2);  // floor(1000/380)
}
