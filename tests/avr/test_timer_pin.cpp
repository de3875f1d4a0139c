// Compare output pins reconstructed from register writes, against the datasheets.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "servoscope/avr/timer_pin.hpp"

using namespace servoscope;

namespace {
struct PinRun {
  explicit PinRun(CompareOutput out = kOC1A) : pin(out, [this](std::uint64_t c, int l) { edges.emplace_back(c, l); }) {}
  std::vector<std::pair<std::uint64_t, int>> edges;
  TimerPin pin;
  // widths and periods, in CPU cycles, of the high pulses seen
  std::vector<std::uint64_t> widths() const {
    std::vector<std::uint64_t> w;
    for (std::size_t i = 0; i + 1 < edges.size(); ++i)
      if (edges[i].second == 1 && edges[i + 1].second == 0) w.push_back(edges[i + 1].first - edges[i].first);
    return w;
  }
  std::vector<std::uint64_t> periods() const {
    std::vector<std::uint64_t> p;
    std::uint64_t last = 0;
    bool have = false;
    for (auto& [c, l] : edges)
      if (l == 1) {
        if (have) p.push_back(c - last);
        last = c;
        have = true;
      }
    return p;
  }
};

void servo_mode14(PinRun& r, std::uint16_t ocr) {
  r.pin.write16(0, TimerReg::icr_l, 39999);  // ICR1: 20 ms at prescaler 8
  r.pin.write16(0, TimerReg::ocr_a_l, ocr);
  r.pin.write(0, TimerReg::ctrl_a, 0x82);  // COM1A1, WGM11
  r.pin.write(0, TimerReg::ctrl_b, 0x1a);  // WGM13 WGM12, CS11
}
}  // namespace

TEST(TimerPin, FastPwmMode14ServoFrame) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.run_until(5 * 320000);
  ASSERT_GE(r.widths().size(), 4u);
  for (auto w : r.widths()) EXPECT_EQ(w, 3000u * 8);  // OCR1A + 1 ticks
  for (auto p : r.periods()) EXPECT_EQ(p, 40000u * 8);
  EXPECT_EQ(r.edges[0], (std::pair<std::uint64_t, int>{0, 1}));
}

TEST(TimerPin, Mode14OcrIsLatchedAtBottom) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.write16(320000 + 90, TimerReg::ocr_a_l, 3777);  // written in frame 1, just after its BOTTOM
  r.pin.run_until(4 * 320000 + 1);
  auto w = r.widths();
  ASSERT_GE(w.size(), 3u);
  EXPECT_EQ(w[0], 3000u * 8);
  EXPECT_EQ(w[1], 3000u * 8);  // frame 1 keeps the old value
  EXPECT_EQ(w[2], 3778u * 8);  // frame 2 has the new one
}

TEST(TimerPin, PrescalerChangeStretchesTheFrame) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.write(320000, TimerReg::ctrl_b, 0x1b);  // prescaler 64
  r.pin.run_until(320000 + 3 * 2560000 + 1);
  auto p = r.periods();
  ASSERT_GE(p.size(), 2u);
  EXPECT_EQ(p.back(), 40000u * 64);
}

TEST(TimerPin, StoppingTheClockFreezesTheCounter) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.write(100000, TimerReg::ctrl_b, 0x18);  // stop (CS = 0) while low
  r.pin.write(180000, TimerReg::ctrl_b, 0x1a);  // restart 80000 cycles later
  r.pin.run_until(3 * 320000);
  auto p = r.periods();
  ASSERT_GE(p.size(), 1u);
  EXPECT_EQ(p[0], 40000u * 8 + 80000);
}

TEST(TimerPin, PhaseCorrectMode10IsTwiceOcr) {
  PinRun r;
  r.pin.write16(0, TimerReg::icr_l, 20000);
  r.pin.write16(0, TimerReg::ocr_a_l, 1500);
  r.pin.write(0, TimerReg::ctrl_a, 0x82);  // COM1A1, WGM11: mode 10 with WGM13
  r.pin.write(0, TimerReg::ctrl_b, 0x12);  // WGM13, CS11
  r.pin.run_until(5 * 320000);
  // the output changes only on compare matches (cleared counting up, set
  // counting down; datasheet table 16-3), never at BOTTOM: from the start
  // (TCNT1 = 0, the pin low) the first pulse is a whole one, centred on the
  // next BOTTOM
  auto w = r.widths();
  auto p = r.periods();
  ASSERT_GE(w.size(), 3u);
  const auto first_rise = std::find_if(r.edges.begin(), r.edges.end(), [](auto& e) { return e.second == 1; });
  ASSERT_NE(first_rise, r.edges.end());
  EXPECT_EQ(first_rise->first, (2u * 20000 - 1500) * 8);  // the first down-count match
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_EQ(w[i], 2u * 1500 * 8);
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_EQ(p[i], 2u * 20000 * 8);
}

TEST(TimerPin, CtcTogglesAndGlitchesWhenOcrDropsBelowTheCount) {
  PinRun r;
  r.pin.write16(0, TimerReg::ocr_a_l, 999);
  r.pin.write(0, TimerReg::ctrl_a, 0x40);  // COM1A0: toggle
  r.pin.write(0, TimerReg::ctrl_b, 0x09);  // WGM12 (mode 4), CS10
  r.pin.run_until(3500);
  ASSERT_GE(r.edges.size(), 3u);
  EXPECT_EQ(r.edges[1].first - r.edges[0].first, 1000u);  // TOP + 1 cycles between toggles
  // OCR1A written below TCNT1: no match until the counter has run through 0xFFFF
  PinRun g;
  g.pin.write16(0, TimerReg::ocr_a_l, 999);
  g.pin.write(0, TimerReg::ctrl_a, 0x40);
  g.pin.write(0, TimerReg::ctrl_b, 0x09);
  g.pin.write16(1500, TimerReg::ocr_a_l, 100);  // TCNT1 is 500 here
  g.pin.run_until(80000);
  ASSERT_GE(g.edges.size(), 2u);
  EXPECT_EQ(g.edges[1].first, 1000 + 65536 + 100u);
}

// Registers that toggle the pin every few cycles: the model stops once past
// ChangeBudget::kFree pin changes they come faster than once per kCyclesPerChange
// cycles, where it got to, instead of running for hours.
TEST(TimerPin, StopsAfterItsBudgetOfChanges) {
  PinRun r;
  r.pin.write16(0, TimerReg::icr_l, 10);  // TOP = 10: an 11-cycle period at prescaler 1
  r.pin.write16(0, TimerReg::ocr_a_l, 5);
  r.pin.write(0, TimerReg::ctrl_a, 0x82);
  r.pin.write(0, TimerReg::ctrl_b, 0x19);  // mode 14, CS10
  r.pin.run_until(64'000'000);          // 4 s at 16 MHz: 11.6 M changes asked
  EXPECT_TRUE(r.pin.exhausted());
  // 1 Mi changes by cycle 5.77 M, whose 5.77 M / 8192 = 704 more are allowed
  const std::size_t n = r.edges.size();
  EXPECT_GE(n, ChangeBudget::kFree + 700);
  EXPECT_LE(n, ChangeBudget::kFree + 710);
  // the last change is where the budget ran out, about 5.5 cycles a change in
  EXPECT_NEAR(static_cast<double>(r.pin.budget().exhausted_at()), static_cast<double>(n) * 5.5, 11.0);
  EXPECT_FALSE(r.pin.budget().at_ceiling());
  EXPECT_EQ(r.pin.budget().refusal("the pin", 16'000'000),
            fmt::format("the registers toggle the pin more than 1048576 times, and more often than once per 8192 cycles, "
                        "by cycle {} ({:.6f} s): no servo signal, and more than servoscope rebuilds",
                        r.pin.budget().exhausted_at(), static_cast<double>(r.pin.budget().exhausted_at()) / 16e6));
  r.pin.write(70'000'000, TimerReg::ctrl_b, 0x1a);  // later writes are ignored
  r.pin.run_until(80'000'000);
  EXPECT_EQ(r.edges.size(), n);
}

// The fuzz harnesses' lower ceiling (fuzz/harness.cpp), which the PWM
// model shares: a 50 Hz servo frame (Timer1 mode 14, ICR1 = 39999 at /8, a
// 1.5 ms pulse: 100 changes a second) stops at that many changes in all,
// though it changes far slower than the budget's rate, and says so.
TEST(TimerPin, TheSharedCeilingOfChangesStopsTheModelWhereItIsReached) {
  const std::uint64_t was = ChangeBudget::ceiling();
  ChangeBudget::limit(101);  // the reset level and 50 pulses
  PinRun r;
  r.pin.reset(0);
  r.pin.write16(0, TimerReg::icr_l, 39999);
  r.pin.write16(0, TimerReg::ocr_a_l, 2999);
  r.pin.write(0, TimerReg::ctrl_a, 0x82);
  r.pin.write(0, TimerReg::ctrl_b, 0x1a);  // mode 14, clk/8
  r.pin.run_until(100ull * 320'000);      // 100 frames of 20 ms at 16 MHz: 200 changes asked for
  const bool at_ceiling = r.pin.budget().at_ceiling();
  const std::string why = r.pin.budget().refusal("the pin", 16'000'000);
  ChangeBudget::limit(was);
  EXPECT_TRUE(at_ceiling);
  EXPECT_TRUE(r.pin.exhausted());
  EXPECT_EQ(r.edges.size(), 101u);  // the reset level, 50 rises and 50 falls
  EXPECT_EQ(r.widths().size(), 50u);
  EXPECT_EQ(r.widths().front(), 24'000u);  // (OCR1A + 1) × 8 cycles: 1.5 ms
  // the 51st rise, at the 51st frame's start
  EXPECT_EQ(r.pin.budget().exhausted_at(), r.edges[1].first + 50ull * 320'000);
  EXPECT_EQ(why.substr(0, 45), "the registers toggle the pin more than 101 ti");
  EXPECT_NE(why.find("s; 0 days of a 50 Hz servo)"), std::string::npos) << why;  // 101 changes: 1 s of frames
  // the real ceiling: 2^29 changes, 62 days of 100 changes a second
  EXPECT_EQ(ChangeBudget::ceiling(), std::uint64_t{1} << 29);
  EXPECT_EQ(std::llround((1ull << 29) / 100.0 / 86400.0), 62);
}

// A servo frame for 9223 s (461 k frames, 922 k changes) stays inside the
// budget; for longer, tests/check/test_long_captures.cpp (30 days).
TEST(TimerPin, AServoFrameNeverReachesTheBudget) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.run_until(9223ull * 16'000'000);
  EXPECT_FALSE(r.pin.exhausted());
  EXPECT_EQ(r.widths().size(), 461150u);
}

// OC1B beside OC1A in mode 14: the same counter and TOP, its own compare
// register; the datasheet's width (OCR1B + 1 ticks) and period (ICR1 + 1).
TEST(TimerPin, Oc1bInMode14HasItsOwnWidth) {
  PinRun b(CompareOutput{1, 1, TimerLayout::t16});
  b.pin.write16(0, TimerReg::icr_l, 39999);
  b.pin.write16(0, TimerReg::ocr_a_l, 2999);
  b.pin.write16(0, TimerReg::ocr_b_l, 1999);
  b.pin.write(0, TimerReg::ctrl_a, 0xa2);  // COM1A1, COM1B1, WGM11
  b.pin.write(0, TimerReg::ctrl_b, 0x1a);  // WGM13 WGM12, CS11
  b.pin.run_until(5 * 320000);
  ASSERT_GE(b.widths().size(), 4u);
  for (auto w : b.widths()) EXPECT_EQ(w, 2000u * 8);
  for (auto p : b.periods()) EXPECT_EQ(p, 40000u * 8);
  // COM1B = 00: OC1B is the port's, the model draws nothing on it
  PinRun off(CompareOutput{1, 1, TimerLayout::t16});
  off.pin.write16(0, TimerReg::icr_l, 39999);
  off.pin.write16(0, TimerReg::ocr_b_l, 1999);
  off.pin.write(0, TimerReg::ctrl_a, 0x82);
  off.pin.write(0, TimerReg::ctrl_b, 0x1a);
  off.pin.run_until(5 * 320000);
  EXPECT_TRUE(off.widths().empty());
}

// Mode 15: TOP is OCR1A (double-buffered), OC1B the PWM output, and OC1A
// with COM1A = 01 toggles at TOP: a square wave of twice the frame.
TEST(TimerPin, Mode15TopIsOcr1aAndOc1aToggles) {
  PinRun b(CompareOutput{1, 1, TimerLayout::t16});
  b.pin.write16(0, TimerReg::ocr_a_l, 39999);
  b.pin.write16(0, TimerReg::ocr_b_l, 2999);
  b.pin.write(0, TimerReg::ctrl_a, 0x63);  // COM1A0, COM1B1, WGM11 WGM10
  b.pin.write(0, TimerReg::ctrl_b, 0x1a);  // WGM13 WGM12, CS11
  b.pin.run_until(5 * 320000);
  ASSERT_GE(b.widths().size(), 4u);
  for (auto w : b.widths()) EXPECT_EQ(w, 3000u * 8);
  for (auto p : b.periods()) EXPECT_EQ(p, 40000u * 8);
  PinRun a;
  a.pin.write16(0, TimerReg::ocr_a_l, 39999);
  a.pin.write(0, TimerReg::ctrl_a, 0x43);  // COM1A0, WGM11 WGM10
  a.pin.write(0, TimerReg::ctrl_b, 0x1a);
  a.pin.run_until(5 * 320000);
  ASSERT_GE(a.edges.size(), 5u);
  for (std::size_t i = 2; i < a.edges.size(); ++i) EXPECT_EQ(a.edges[i].first - a.edges[i - 1].first, 40000u * 8);
}

// Timer2 of the ATmega328P, fast PWM with TOP = 0xFF at prescaler 1024 (the
// Arduino-style Timer2 servo at 16 MHz): OCR2A + 1 ticks every 256 ticks.
TEST(TimerPin, Timer2FastPwmOnOc2a) {
  PinRun r(CompareOutput{2, 0, TimerLayout::t8});
  r.pin.write(0, TimerReg::ocr_a_l, 23);
  r.pin.write(0, TimerReg::ctrl_a, 0x83);  // COM2A1, WGM21 WGM20 (mode 3)
  r.pin.write(0, TimerReg::ctrl_b, 0x07);  // CS = 7: 1024
  r.pin.run_until(6 * 256 * 1024);
  ASSERT_GE(r.widths().size(), 5u);
  for (auto w : r.widths()) EXPECT_EQ(w, 24u * 1024);
  for (auto p : r.periods()) EXPECT_EQ(p, 256u * 1024);
}

// Timer0 phase correct with TOP = OCR0A (mode 5) on OC0B: high for twice
// OCR0B ticks around each BOTTOM, a period of twice TOP.
TEST(TimerPin, Timer0PhaseCorrectOnOc0b) {
  PinRun r(CompareOutput{0, 1, TimerLayout::t8});
  r.pin.write(0, TimerReg::ocr_a_l, 200);
  r.pin.write(0, TimerReg::ocr_b_l, 50);
  r.pin.write(0, TimerReg::ctrl_a, 0x21);  // COM0B1, WGM00
  r.pin.write(0, TimerReg::ctrl_b, 0x0b);  // WGM02, CS = 3: 64
  r.pin.run_until(6 * 400 * 64);
  ASSERT_GE(r.widths().size(), 4u);
  for (auto w : r.widths()) EXPECT_EQ(w, 2u * 50 * 64);
  for (auto p : r.periods()) EXPECT_EQ(p, 2u * 200 * 64);
}

// The ATmega8's Timer2 in CTC with COM20 = 1 toggles OC2 every OCR2 + 1
// ticks; an OCR2 written below TCNT2 waits for the 8-bit counter to wrap at 0xFF.
TEST(TimerPin, Atmega8Timer2CtcTogglesAndWrapsAtEightBits) {
  PinRun r(CompareOutput{2, 0, TimerLayout::t8_single});
  r.pin.write(0, TimerReg::ocr_a_l, 11);
  r.pin.write(0, TimerReg::ctrl_a, 0x1f);  // WGM21, COM20, CS = 7: 1024
  r.pin.run_until(4 * 12 * 1024);
  // the match as TCNT2 reaches OCR2 (then cleared at the next tick): the
  // first toggle after 11 ticks, then one every 12
  ASSERT_EQ(r.edges.size(), 4u);
  for (std::size_t i = 0; i < r.edges.size(); ++i) EXPECT_EQ(r.edges[i].first, (11u + i * 12) * 1024);
  PinRun g(CompareOutput{2, 0, TimerLayout::t8_single});
  g.pin.write(0, TimerReg::ocr_a_l, 100);
  g.pin.write(0, TimerReg::ctrl_a, 0x19);  // WGM21, COM20, CS = 1
  g.pin.write(50, TimerReg::ocr_a_l, 10);  // TCNT2 is 50
  g.pin.run_until(1000);
  ASSERT_GE(g.edges.size(), 1u);
  EXPECT_EQ(g.edges[0].first, 256u + 10);
}
