#include <gtest/gtest.h>

#include "servoscope/check/register_check.hpp"
#include "servoscope/avr/timer.hpp"

using namespace servoscope;

TEST(Timer, Timer1RegistersDecodeModePrescalerAndCompareOutputs) {
  TimerRegs r(1, TimerLayout::t16);
  r.write(TimerReg::ctrl_a, 0xa2);  // COM1A1, COM1B1, WGM11
  r.write(TimerReg::ctrl_b, 0x1a);  // WGM13, WGM12, CS11
  EXPECT_EQ(r.wgm(), 14);
  EXPECT_EQ(r.mode().wave, Waveform::fast);
  EXPECT_EQ(r.mode().top, TopFrom::icr);
  EXPECT_EQ(r.com(0), 2);
  EXPECT_EQ(r.com(1), 2);
  EXPECT_EQ(r.prescaler(), 8);
  r.write(TimerReg::ctrl_b, 0x1e);  // external clock
  EXPECT_EQ(r.prescaler(), 0);
  EXPECT_EQ(timer_register("OCR1AL"), (TimerRegister{1, TimerLayout::t16, TimerReg::ocr_a_l}));
  EXPECT_EQ(timer_register("OCR1BH"), (TimerRegister{1, TimerLayout::t16, TimerReg::ocr_b_h}));
  EXPECT_FALSE(timer_register("OCR3AL"));
}

// COM = 01 in a PWM mode: the datasheet's tables 16-2 and 16-3 toggle OC1A
// only where TOP is ICR1 or OCR1A, and leave OC1B (and the fixed-TOP modes)
// to the port.
TEST(Timer, Com01DrivesOnlyWhereTheDatasheetToggles) {
  TimerRegs r(1, TimerLayout::t16);
  r.write(TimerReg::ctrl_a, 0x52);  // COM1A0, COM1B0, WGM11
  r.write(TimerReg::ctrl_b, 0x1a);  // mode 14
  EXPECT_TRUE(r.drives(0));
  EXPECT_FALSE(r.drives(1));
  r.write(TimerReg::ctrl_a, 0x51);  // WGM10: with WGM12, mode 5 (fast 8-bit, TOP 0xFF)
  r.write(TimerReg::ctrl_b, 0x0a);
  EXPECT_EQ(r.wgm(), 5);
  EXPECT_FALSE(r.drives(0));
  r.write(TimerReg::ctrl_a, 0x40);  // CTC (mode 4) toggles on any COM = 01
  r.write(TimerReg::ctrl_b, 0x09);
  EXPECT_TRUE(r.drives(0));
  EXPECT_FALSE(r.drives(1));  // COM1B = 00
}

// The 8-bit timers (ATmega328P tables 15-8, 18-8) and the ATmega8's
// TCCR2 (WGM20 in bit 6, COM21:0 in bits 5:4, WGM21 in bit 3).
TEST(Timer, EightBitTimersDecodeTheirOwnLayouts) {
  TimerRegs t2(2, TimerLayout::t8);
  t2.write(TimerReg::ctrl_a, 0x23);  // COM2B1, WGM21 WGM20
  t2.write(TimerReg::ctrl_b, 0x0f);  // WGM22, CS22:0 = 7
  EXPECT_EQ(t2.wgm(), 7);
  EXPECT_EQ(t2.mode().top, TopFrom::ocra);
  EXPECT_EQ(t2.com(1), 2);
  EXPECT_EQ(t2.prescaler(), 1024);
  t2.write(TimerReg::ctrl_b, 0x0b);  // CS = 3: Timer2's 32, not Timer0's 64
  EXPECT_EQ(t2.prescaler(), 32);
  TimerRegs t0(0, TimerLayout::t8);
  t0.write(TimerReg::ctrl_b, 0x03);
  EXPECT_EQ(t0.prescaler(), 64);
  TimerRegs a8(2, TimerLayout::t8_single);
  a8.write(TimerReg::ctrl_a, 0x1f);  // WGM21 (CTC), COM20 (toggle), CS = 7
  EXPECT_EQ(a8.wgm(), 2);
  EXPECT_EQ(a8.mode().wave, Waveform::ctc);
  EXPECT_EQ(a8.com(0), 1);
  EXPECT_TRUE(a8.drives(0));
  EXPECT_EQ(a8.prescaler(), 1024);
  a8.write(TimerReg::ctrl_a, 0x6c);  // WGM20 WGM21 (fast PWM), COM21, CS = 4
  EXPECT_EQ(a8.wgm(), 3);
  EXPECT_EQ(a8.mode().wave, Waveform::fast);
  EXPECT_EQ(a8.prescaler(), 64);
  EXPECT_EQ(timer_register("TCCR2"), (TimerRegister{2, TimerLayout::t8_single, TimerReg::ctrl_a}));
  EXPECT_EQ(timer_register("OCR2B"), (TimerRegister{2, TimerLayout::t8, TimerReg::ocr_b_l}));
}

TEST(Timer, CompareOutputsByName) {
  EXPECT_EQ(compare_output("OC1A"), kOC1A);
  EXPECT_EQ(compare_output("oc1b"), (CompareOutput{1, 1, TimerLayout::t16}));
  EXPECT_EQ(compare_output("OC2"), (CompareOutput{2, 0, TimerLayout::t8_single}));
  EXPECT_EQ(compare_output("OC0B")->name(), "OC0B");
  EXPECT_FALSE(compare_output("OC3A"));
  EXPECT_FALSE(compare_output("PB1"));
  EXPECT_EQ(CompareOutput({1, 1, TimerLayout::t16}).needed(),
            (std::vector<TimerReg>{TimerReg::ctrl_a, TimerReg::ctrl_b, TimerReg::ocr_b_l, TimerReg::ocr_b_h}));
  EXPECT_EQ(register_name(2, TimerLayout::t8, TimerReg::ocr_a_l), "OCR2A");
  EXPECT_EQ(register_name(1, TimerLayout::t16, TimerReg::icr_h), "ICR1H");
}

TEST(Timer, SixteenBitWritesCommitOnTheLowByte) {
  TimerRegs r;
  r.write(TimerReg::ocr_a_h, 0x0b);
  EXPECT_EQ(r.ocr[0], 0);
  r.write(TimerReg::ocr_a_l, 0xb7);
  EXPECT_EQ(r.ocr[0], 0x0bb7);
}

namespace {
// Register writes at 16 MHz as simavr traces them, in 10 ns VCD ticks.
struct Bench {
  Timescale ts{10'000'000};
  ViolationLog log{0};
  RegisterCheck check{ts, 16e6, kOC1A, log};
  static Tick at_cycle(std::uint64_t c) { return static_cast<Tick>(c * 625 / 100); }
  void servo(std::uint16_t ocr) {
    check.write(0, TimerReg::icr_h, 39999 >> 8);
    check.write(0, TimerReg::icr_l, 39999 & 0xff);
    set_ocr(0, ocr);
    check.write(0, TimerReg::ctrl_a, 0x82);
    check.write(0, TimerReg::ctrl_b, 0x1a);
  }
  void set_ocr(std::uint64_t cycle, std::uint16_t ocr) {
    check.write(at_cycle(cycle), TimerReg::ocr_a_h, static_cast<std::uint8_t>(ocr >> 8));
    check.write(at_cycle(cycle), TimerReg::ocr_a_l, static_cast<std::uint8_t>(ocr & 0xff));
  }
  // a pulse on the pin of `ticks` timer ticks in frame k
  void pin(int k, std::uint64_t ticks) {
    const std::uint64_t rise = static_cast<std::uint64_t>(k) * 320000;
    check.on_pulse({at_cycle(rise), at_cycle(rise + ticks * 8), at_cycle(rise + 320000) - at_cycle(rise), 1, 2}, -1);
  }
};
}  // namespace

TEST(RegisterCheck, ThePinMatchingTheRegistersPasses) {
  Bench b;
  b.servo(2999);
  for (int k = 0; k < 5; ++k) b.pin(k, 3000);
  b.set_ocr(5 * 320000 + 90, 3777);  // after BOTTOM of frame 5: the chip latches it at frame 6
  b.pin(5, 3000);
  for (int k = 6; k < 9; ++k) b.pin(k, 3778);
  EXPECT_EQ(b.log.total(), 0u);
}

TEST(RegisterCheck, Simavr16BugShowsAsMismatch) {
  // simavr 1.6 keeps the first width in mode 14: the registers say otherwise
  Bench b;
  b.servo(2999);
  b.pin(0, 3000);
  b.set_ocr(320000 + 90, 3777);
  for (int k = 1; k < 5; ++k) b.pin(k, 3000);
  EXPECT_EQ(b.log.count(Rule::register_mismatch), 3u);  // frames 2, 3, 4
  EXPECT_EQ(b.log.kept()[0].limit, 3778 * 8 * 62'500'000LL);
}

TEST(RegisterCheck, AClockRestartInTheFrameIsAnArtefact) {
  Bench b;
  b.servo(2999);
  b.pin(0, 3000);
  b.set_ocr(320000 + 90, 3777);
  b.check.write(Bench::at_cycle(320000 + 92), TimerReg::ctrl_b, 0x18);  // the work-around
  b.check.write(Bench::at_cycle(320000 + 94), TimerReg::ctrl_b, 0x1a);
  b.pin(1, 3778 + 11);  // simavr: the new width at once, a little long
  b.pin(2, 3778);
  EXPECT_EQ(b.log.total(), 0u);
  EXPECT_EQ(b.check.artefacts(), 1u);
}
