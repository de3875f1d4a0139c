#include <gtest/gtest.h>

#include "servoscope/timer1.hpp"

using namespace servoscope;

namespace {
Timer1Regs regs(int wgm, int com, int cs, int ocr, int icr) {
  Timer1Regs r;
  r.write(T1Reg::tccr1a, static_cast<std::uint8_t>(com << 6 | (wgm & 3)));
  r.write(T1Reg::tccr1b, static_cast<std::uint8_t>((wgm >> 2) << 3 | cs));
  r.write(T1Reg::ocr1ah, static_cast<std::uint8_t>(ocr >> 8));
  r.write(T1Reg::ocr1al, static_cast<std::uint8_t>(ocr & 0xff));
  r.write(T1Reg::icr1h, static_cast<std::uint8_t>(icr >> 8));
  r.write(T1Reg::icr1l, static_cast<std::uint8_t>(icr & 0xff));
  return r;
}
}  // namespace

TEST(Timer1, FastPwmMode14IsOcrPlusOneTicks) {
  auto r = regs(14, 2, 2, 2999, 39999);  // prescaler 8: 1.5 ms at 16 MHz
  EXPECT_EQ(r.wgm(), 14);
  EXPECT_EQ(r.prescaler(), 8);
  EXPECT_EQ(r.high_cycles(), 3000 * 8);
  EXPECT_EQ(regs(14, 3, 2, 2999, 39999).high_cycles(), (39999 - 2999) * 8);  // inverting
  EXPECT_FALSE(regs(14, 2, 2, 40000, 39999).high_cycles());                  // OCR1A beyond TOP: no pulse
}

TEST(Timer1, PhaseCorrectAndFrequencyCorrectAreTwiceOcr) {
  EXPECT_EQ(regs(10, 2, 2, 1500, 20000).high_cycles(), 2 * 1500 * 8);
  EXPECT_EQ(regs(8, 2, 2, 1500, 20000).high_cycles(), 2 * 1500 * 8);
  EXPECT_EQ(regs(8, 3, 1, 1500, 20000).high_cycles(), 2 * (20000 - 1500));
}

TEST(Timer1, CtcTogglesEveryTopPlusOneTicks) {
  EXPECT_EQ(regs(4, 1, 3, 999, 0).high_cycles(), 1000 * 64);
  EXPECT_EQ(regs(12, 1, 3, 5, 1999).high_cycles(), 2000 * 64);
  EXPECT_FALSE(regs(4, 2, 3, 999, 0).high_cycles());  // COM1A=2 in CTC: no toggle
}

TEST(Timer1, StoppedOrDisconnectedGivesNoExpectation) {
  EXPECT_FALSE(regs(14, 2, 0, 2999, 39999).high_cycles());
  EXPECT_FALSE(regs(14, 0, 2, 2999, 39999).high_cycles());
  EXPECT_FALSE(regs(14, 2, 6, 2999, 39999).high_cycles());  // external clock
}

TEST(Timer1, SixteenBitWritesCommitOnTheLowByte) {
  Timer1Regs r;
  r.write(T1Reg::ocr1ah, 0x0b);
  EXPECT_EQ(r.ocr1a, 0);
  r.write(T1Reg::ocr1al, 0xb7);
  EXPECT_EQ(r.ocr1a, 0x0bb7);
}

TEST(Timer1, HistoryFindsTheRegistersInForceAndTheRestarts) {
  Timer1History h;
  h.write(100, T1Reg::tccr1b, 0x1a);  // mode 14 high bits, prescaler 8
  h.write(200, T1Reg::ocr1al, 50);
  h.write(300, T1Reg::tccr1b, 0x18);  // clock stopped ...
  h.write(301, T1Reg::tccr1b, 0x1a);  // ... and restarted: the simavr work-around
  EXPECT_EQ(h.at(150).ocr1a, 0);
  EXPECT_EQ(h.at(250).ocr1a, 50);
  EXPECT_EQ(h.at(99).tccr1b, 0);
  EXPECT_TRUE(h.restarted_within(250, 350));
  EXPECT_FALSE(h.restarted_within(301, 400));
  h.forget_before(260);
  EXPECT_EQ(h.at(260).ocr1a, 50);
  EXPECT_EQ(h.at(400).prescaler(), 8);
}
