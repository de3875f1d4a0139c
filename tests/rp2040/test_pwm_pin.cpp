// The RP2040 PWM slice rebuilt from register writes, against the datasheet
// (§4.5.2: figures 103–105, the divider's arithmetic, the double buffers)
// and pico-sdk's account of a stopped slice.
#include <gtest/gtest.h>

#include <vector>

#include "servoscope/rp2040/pwm.hpp"

using namespace servoscope;

namespace {
struct SliceRun {
  explicit SliceRun(PwmChannel ch = {0, 0}) : pin(ch, [this](std::uint64_t c, int l) { edges.emplace_back(c, l); }) { pin.reset(0); }
  std::vector<std::pair<std::uint64_t, int>> edges;
  PwmPin pin;
  std::vector<std::uint64_t> widths() const {
    std::vector<std::uint64_t> w;
    for (std::size_t i = 0; i + 1 < edges.size(); ++i)
      if (edges[i].second == 1 && edges[i + 1].second == 0) w.push_back(edges[i + 1].first - edges[i].first);
    return w;
  }
  std::vector<std::uint64_t> rises() const {
    std::vector<std::uint64_t> r;
    for (auto& [c, l] : edges)
      if (l == 1) r.push_back(c);
    return r;
  }
};
constexpr std::uint32_t div_of(unsigned i, unsigned f) { return i << 4 | f; }

// The servo set-up of firmware/rp2040/corridor_rp2040.c: DIV 62 + 8/16, TOP 39999.
void servo(SliceRun& r, std::uint32_t cc, std::uint64_t at = 1000) {
  r.pin.write(at, PwmReg::div, div_of(62, 8));
  r.pin.write(at, PwmReg::top, 39999);
  r.pin.write(at, PwmReg::cc, cc);
  r.pin.write(at, PwmReg::csr, PwmSliceRegs::kEn);
}
}  // namespace

TEST(PwmPin, ServoFrameIsTopPlusOneCountsOfDivCycles) {
  SliceRun r;
  servo(r, 3000);
  r.pin.run_until(1000 + 10 * 2'500'000 - 1);  // (the 11th rise is at the end)
  // high from the start, for CC counts of 62.5 cycles: 1.5 ms at 125 MHz
  ASSERT_GE(r.edges.size(), 20u);
  EXPECT_EQ(r.edges[1].first, 1000u);  // (edges[0]: the reset level)
  for (std::uint64_t w : r.widths()) EXPECT_EQ(w, 187'500u);
  const auto rises = r.rises();
  for (std::size_t i = 1; i < rises.size(); ++i) EXPECT_EQ(rises[i] - rises[i - 1], 2'500'000u);  // 20 ms
  EXPECT_EQ(rises.size(), 10u);
}

TEST(PwmPin, Figure103TopThreeGivesAQuarterAndThreeQuarters) {
  SliceRun a({0, 0}), b({0, 1});
  for (SliceRun* r : {&a, &b}) {
    r->pin.write(0, PwmReg::top, 3);
    r->pin.write(0, PwmReg::cc, 3u << 16 | 1u);  // B = 3, A = 1
    r->pin.write(0, PwmReg::csr, PwmSliceRegs::kEn);
    r->pin.run_until(4 * 8);
  }
  for (std::uint64_t w : a.widths()) EXPECT_EQ(w, 1u);
  for (std::uint64_t w : b.widths()) EXPECT_EQ(w, 3u);
  EXPECT_EQ(a.rises(), b.rises());  // "the rising edges of A and B are always aligned"
  EXPECT_EQ(a.rises(), (std::vector<std::uint64_t>{0, 4, 8, 12, 16, 20, 24, 28, 32}));
}

TEST(PwmPin, ZeroAndTopPlusOneAreGlitchFree) {
  SliceRun zero, full;
  zero.pin.write(0, PwmReg::top, 254);
  zero.pin.write(0, PwmReg::cc, 0);
  zero.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn);
  full.pin.write(0, PwmReg::top, 254);
  full.pin.write(0, PwmReg::cc, 255);
  full.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn);
  zero.pin.run_until(100'000);
  full.pin.run_until(100'000);
  EXPECT_EQ(zero.edges.size(), 1u);  // the reset level only: 0 %
  ASSERT_EQ(full.edges.size(), 2u);  // one rise, never a fall: 100 %
  EXPECT_EQ(full.edges[1], (std::pair<std::uint64_t, int>{0, 1}));
}

TEST(PwmPin, PhaseCorrectHalvesTheFrequencyAndCentresThePulse) {
  SliceRun r;
  r.pin.write(0, PwmReg::top, 3);
  r.pin.write(0, PwmReg::cc, 1);
  r.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn | PwmSliceRegs::kPhCorrect);
  r.pin.run_until(40);
  // 0 1 2 3 3 2 1 0 | 0 1 …: 2 (TOP + 1) = 8 counts a period, high while
  // below CC both ways: the count 0 at the end of one period and the 0 at
  // the start of the next
  const auto rises = r.rises();
  ASSERT_GE(rises.size(), 4u);
  for (std::size_t i = 2; i < rises.size(); ++i) EXPECT_EQ(rises[i] - rises[i - 1], 8u);
  const auto w = r.widths();
  for (std::size_t i = 1; i < w.size(); ++i) EXPECT_EQ(w[i], 2u);  // 2 CC counts, across the bottom
}

TEST(PwmPin, CcIsLatchedAtTheWrapNotWhenWritten) {
  SliceRun r;
  servo(r, 3000, 0);
  r.pin.run_until(1'000'000);               // mid-frame (8 ms in), the pulse over
  r.pin.write(1'000'000, PwmReg::cc, 4000);  // takes effect at the next wrap
  r.pin.write(2'000'000, PwmReg::cc, 2000);  // and this one overwrites it before then
  r.pin.run_until(3 * 2'500'000);
  const auto w = r.widths();
  ASSERT_GE(w.size(), 3u);
  EXPECT_EQ(w[0], 187'500u);
  EXPECT_EQ(w[1], 125'000u);  // the last value written before the wrap: 1 ms
}

TEST(PwmPin, TopIsDoubleBufferedToo) {
  SliceRun r;
  servo(r, 3000, 0);
  r.pin.run_until(100'000);
  r.pin.write(100'000, PwmReg::top, 19999);  // 10 ms frames from the next wrap
  r.pin.run_until(2'500'000 + 3 * 1'250'000);
  const auto rises = r.rises();
  ASSERT_GE(rises.size(), 4u);
  EXPECT_EQ(rises[1] - rises[0], 2'500'000u);
  EXPECT_EQ(rises[2] - rises[1], 1'250'000u);
}

TEST(PwmPin, DivIntZeroDividesBy256) {
  SliceRun r;
  r.pin.write(0, PwmReg::div, div_of(0, 0));
  r.pin.write(0, PwmReg::top, 9);
  r.pin.write(0, PwmReg::cc, 5);
  r.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn);
  r.pin.run_until(3 * 10 * 256);
  for (std::uint64_t w : r.widths()) EXPECT_EQ(w, 5u * 256);
  EXPECT_EQ(r.rises(), (std::vector<std::uint64_t>{0, 2560, 5120, 7680}));
}

TEST(PwmPin, FractionalDividerAveragesExactlyWithOneCycleSteps) {
  SliceRun r;
  r.pin.write(0, PwmReg::div, div_of(1, 8));  // 1.5 cycles a count
  r.pin.write(0, PwmReg::top, 9);
  r.pin.write(0, PwmReg::cc, 3);
  r.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn);
  r.pin.run_until(150);
  const auto rises = r.rises();
  ASSERT_EQ(rises.size(), 11u);
  for (std::size_t i = 1; i < rises.size(); ++i) EXPECT_EQ(rises[i] - rises[i - 1], 15u);  // 10 counts × 1.5, exact
  for (std::uint64_t w : r.widths()) EXPECT_TRUE(w == 4 || w == 5) << w;  // 3 × 1.5, by whole cycles
}

TEST(PwmPin, AStoppedSliceHoldsItsLevelAndResumes) {
  SliceRun r;
  servo(r, 3000, 0);
  r.pin.write(100'000, PwmReg::csr, 0);  // stopped while high, 1600 counts in
  r.pin.run_until(10'000'000);
  ASSERT_EQ(r.edges.size(), 2u);  // high, and it stays high (pico-sdk: pwm_set_enabled)
  r.pin.write(10'000'000, PwmReg::en, 1u);  // PWM_EN's bit 0: slice 0 again
  r.pin.run_until(20'000'000);
  // the rest of the pulse: 1400 counts from the restart
  ASSERT_GE(r.edges.size(), 3u);
  EXPECT_EQ(r.edges[2], (std::pair<std::uint64_t, int>{10'000'000 + 87'500, 0}));
}

TEST(PwmPin, PwmEnEnablesOnlyTheSlicesItsBitsName) {
  SliceRun s0({0, 0}), s3({3, 1});
  for (SliceRun* r : {&s0, &s3}) {
    r->pin.write(0, PwmReg::top, 9);
    r->pin.write(0, PwmReg::cc, 5u << 16 | 5u);
    r->pin.write(0, PwmReg::en, 1u << 3);
    r->pin.run_until(100);
  }
  EXPECT_EQ(s0.edges.size(), 1u);  // bit 0 clear: slice 0 still stopped
  EXPECT_GT(s3.edges.size(), 10u);
}

TEST(PwmPin, InversionAndChannelB) {
  SliceRun r({2, 1});
  r.pin.write(0, PwmReg::top, 9);
  r.pin.write(0, PwmReg::cc, 3u << 16);
  r.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn | PwmSliceRegs::kBInv);
  r.pin.run_until(30);
  // B below 3 for 3 of 10 counts, inverted: low for 3, high for 7
  for (std::uint64_t w : r.widths()) EXPECT_EQ(w, 7u);
}

TEST(PwmPin, PhaseAdvanceMovesAStoppedPinAsIfCounting) {
  SliceRun r;
  r.pin.write(0, PwmReg::top, 0);
  r.pin.write(0, PwmReg::cc, 1);  // CC = TOP + 1: high once counted
  r.pin.write(10, PwmReg::csr, PwmSliceRegs::kPhAdv);  // one count, slice stopped
  ASSERT_EQ(r.edges.size(), 2u);
  EXPECT_EQ(r.edges[1], (std::pair<std::uint64_t, int>{10, 1}));
  EXPECT_FALSE(r.pin.regs().enabled());
}

TEST(PwmPin, GatedOrEdgeCountingModesStopTheModel) {
  SliceRun r;
  r.pin.write(0, PwmReg::csr, PwmSliceRegs::kEn | 1u << 4);  // DIVMODE 1: gated by the B pin
  EXPECT_TRUE(r.pin.gated());
  r.pin.run_until(1'000'000);
  EXPECT_EQ(r.edges.size(), 1u);
}

TEST(PwmPin, AnHourOfFramesIsExactToTheCycle) {
  SliceRun r;
  servo(r, 3000, 0);
  const std::uint64_t hour = 3600ull * 125'000'000;
  r.pin.run_until(hour - 1);
  EXPECT_EQ(r.rises().size(), 180'000u);  // 50 Hz × 3600 s
  EXPECT_EQ(r.rises().back(), 179'999ull * 2'500'000);
  EXPECT_FALSE(r.pin.exhausted());
}

// The fuzz harnesses' lower ceiling (fuzz/harness.cpp): the model stops at
// that many changes in all, however slowly the pin changes, and says so.
TEST(PwmPin, TheCeilingOfChangesStopsTheModelWhereItIsReached) {
  const std::uint64_t was = ChangeBudget::ceiling();
  ChangeBudget::limit(101);  // the reset level and 50 pulses
  SliceRun r;
  servo(r, 3000, 0);
  r.pin.run_until(100ull * 2'500'000);  // 100 frames: 200 changes asked for
  const bool at_ceiling = r.pin.budget().at_ceiling();
  ChangeBudget::limit(was);
  EXPECT_TRUE(at_ceiling);
  EXPECT_FALSE(r.pin.budget().at_ceiling());  // (against the ceiling of now)
  EXPECT_EQ(r.edges.size(), 101u);
  EXPECT_EQ(r.widths().size(), 50u);
  EXPECT_TRUE(r.pin.exhausted());
  EXPECT_EQ(r.pin.budget().exhausted_at(), 50ull * 2'500'000);  // the 51st rise, which was not drawn
  // the real ceiling, 2^29, is far beyond an hour (180 000 frames: above)
  EXPECT_EQ(ChangeBudget::ceiling(), std::uint64_t{1} << 29);
}

TEST(PwmNames, RegistersChannelsAndGpios) {
  EXPECT_EQ(pwm_register("PWM_CH3_CC"), (PwmRegister{3, PwmReg::cc}));
  EXPECT_EQ(pwm_register("pwm_ch7_top"), (PwmRegister{7, PwmReg::top}));
  EXPECT_EQ(pwm_register("PWM_EN"), (PwmRegister{-1, PwmReg::en}));
  EXPECT_EQ(pwm_register("PWM_INTS"), (PwmRegister{-1, PwmReg::ints}));
  EXPECT_FALSE(pwm_register("PWM_CH8_CC"));
  EXPECT_FALSE(pwm_register("PWM_CH0_CCX"));
  EXPECT_TRUE(pwm_namespace("PWM_CH0_CCX"));
  EXPECT_EQ(pwm_register_name(5, PwmReg::div), "PWM_CH5_DIV");
  EXPECT_EQ(pwm_register_name(-1, PwmReg::intf), "PWM_INTF");
  // table 525: GPIO n → slice (n / 2) mod 8, A for even n
  EXPECT_EQ(pwm_channel("GPIO0"), (PwmChannel{0, 0}));
  EXPECT_EQ(pwm_channel("GPIO9"), (PwmChannel{4, 1}));
  EXPECT_EQ(pwm_channel("GPIO16"), (PwmChannel{0, 0}));
  EXPECT_EQ(pwm_channel("GPIO29"), (PwmChannel{6, 1}));
  EXPECT_FALSE(pwm_channel("GPIO30"));
  EXPECT_EQ(pwm_channel("PWM4A"), (PwmChannel{4, 0}));
  EXPECT_EQ(pwm_channel("pwm7b"), (PwmChannel{7, 1}));
  EXPECT_FALSE(pwm_channel("PWM8A"));
  EXPECT_EQ(PwmChannel({4, 1}).name(), "PWM4B");
}
