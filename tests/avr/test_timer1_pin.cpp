// The OC1A pin reconstructed from register writes, against the datasheet.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "servoscope/avr/timer1_pin.hpp"

using namespace servoscope;

namespace {
struct PinRun {
  std::vector<std::pair<std::uint64_t, int>> edges;
  Timer1Pin pin{[this](std::uint64_t c, int l) { edges.emplace_back(c, l); }};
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
  r.pin.write16(0, true, 39999);  // ICR1: 20 ms at prescaler 8
  r.pin.write16(0, false, ocr);
  r.pin.write(0, T1Reg::tccr1a, 0x82);  // COM1A1, WGM11
  r.pin.write(0, T1Reg::tccr1b, 0x1a);  // WGM13 WGM12, CS11
}
}  // namespace

TEST(Timer1Pin, FastPwmMode14ServoFrame) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.run_until(5 * 320000);
  ASSERT_GE(r.widths().size(), 4u);
  for (auto w : r.widths()) EXPECT_EQ(w, 3000u * 8);  // OCR1A + 1 ticks
  for (auto p : r.periods()) EXPECT_EQ(p, 40000u * 8);
  EXPECT_EQ(r.edges[0], (std::pair<std::uint64_t, int>{0, 1}));
}

TEST(Timer1Pin, Mode14OcrIsLatchedAtBottom) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.write16(320000 + 90, false, 3777);  // written in frame 1, just after its BOTTOM
  r.pin.run_until(4 * 320000 + 1);
  auto w = r.widths();
  ASSERT_GE(w.size(), 3u);
  EXPECT_EQ(w[0], 3000u * 8);
  EXPECT_EQ(w[1], 3000u * 8);  // frame 1 keeps the old value
  EXPECT_EQ(w[2], 3778u * 8);  // frame 2 has the new one
}

TEST(Timer1Pin, PrescalerChangeStretchesTheFrame) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.write(320000, T1Reg::tccr1b, 0x1b);  // prescaler 64
  r.pin.run_until(320000 + 3 * 2560000 + 1);
  auto p = r.periods();
  ASSERT_GE(p.size(), 2u);
  EXPECT_EQ(p.back(), 40000u * 64);
}

TEST(Timer1Pin, StoppingTheClockFreezesTheCounter) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.write(100000, T1Reg::tccr1b, 0x18);  // stop (CS = 0) while low
  r.pin.write(180000, T1Reg::tccr1b, 0x1a);  // restart 80000 cycles later
  r.pin.run_until(3 * 320000);
  auto p = r.periods();
  ASSERT_GE(p.size(), 1u);
  EXPECT_EQ(p[0], 40000u * 8 + 80000);
}

TEST(Timer1Pin, PhaseCorrectMode10IsTwiceOcr) {
  PinRun r;
  r.pin.write16(0, true, 20000);
  r.pin.write16(0, false, 1500);
  r.pin.write(0, T1Reg::tccr1a, 0x82);  // COM1A1, WGM11: mode 10 with WGM13
  r.pin.write(0, T1Reg::tccr1b, 0x12);  // WGM13, CS11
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

TEST(Timer1Pin, CtcTogglesAndGlitchesWhenOcrDropsBelowTheCount) {
  PinRun r;
  r.pin.write16(0, false, 999);
  r.pin.write(0, T1Reg::tccr1a, 0x40);  // COM1A0: toggle
  r.pin.write(0, T1Reg::tccr1b, 0x09);  // WGM12 (mode 4), CS10
  r.pin.run_until(3500);
  ASSERT_GE(r.edges.size(), 3u);
  EXPECT_EQ(r.edges[1].first - r.edges[0].first, 1000u);  // TOP + 1 cycles between toggles
  // OCR1A written below TCNT1: no match until the counter has run through 0xFFFF
  PinRun g;
  g.pin.write16(0, false, 999);
  g.pin.write(0, T1Reg::tccr1a, 0x40);
  g.pin.write(0, T1Reg::tccr1b, 0x09);
  g.pin.write16(1500, false, 100);  // TCNT1 is 500 here
  g.pin.run_until(80000);
  ASSERT_GE(g.edges.size(), 2u);
  EXPECT_EQ(g.edges[1].first, 1000 + 65536 + 100u);
}

// Registers that toggle the pin every few cycles: the model stops after
// kMaxChanges pin changes, where it got to, instead of running for hours.
TEST(Timer1Pin, StopsAfterItsBudgetOfChanges) {
  PinRun r;
  r.pin.write16(0, true, 10);  // TOP = 10: an 11-cycle period at prescaler 1
  r.pin.write16(0, false, 5);
  r.pin.write(0, T1Reg::tccr1a, 0x82);
  r.pin.write(0, T1Reg::tccr1b, 0x19);  // mode 14, CS10
  r.pin.run_until(64'000'000);          // 4 s at 16 MHz: 11.6 M changes asked
  EXPECT_TRUE(r.pin.exhausted());
  EXPECT_EQ(r.edges.size(), Timer1Pin::kMaxChanges);
  // the last change is where the budget ran out, about 1 Mi × 5.5 cycles in
  EXPECT_NEAR(static_cast<double>(r.pin.exhausted_at()), Timer1Pin::kMaxChanges * 5.5, 11.0);
  r.pin.write(70'000'000, T1Reg::tccr1b, 0x1a);  // later writes are ignored
  r.pin.run_until(80'000'000);
  EXPECT_EQ(r.edges.size(), Timer1Pin::kMaxChanges);
}

// A servo frame for the longest capture (9223 s, 461 k frames) stays well
// inside the budget.
TEST(Timer1Pin, AServoFrameNeverReachesTheBudget) {
  PinRun r;
  servo_mode14(r, 2999);
  r.pin.run_until(9223ull * 16'000'000);
  EXPECT_FALSE(r.pin.exhausted());
  EXPECT_EQ(r.widths().size(), 461150u);
}
