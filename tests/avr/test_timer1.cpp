#include <gtest/gtest.h>

#include "servoscope/check/register_check.hpp"
#include "servoscope/avr/timer1.hpp"

using namespace servoscope;

TEST(Timer1, RegistersDecodeModePrescalerAndCompareOutput) {
  Timer1Regs r;
  r.write(T1Reg::tccr1a, 0x82);  // COM1A1, WGM11
  r.write(T1Reg::tccr1b, 0x1a);  // WGM13, WGM12, CS11
  EXPECT_EQ(r.wgm(), 14);
  EXPECT_EQ(r.com1a(), 2);
  EXPECT_EQ(r.prescaler(), 8);
  r.write(T1Reg::tccr1b, 0x1e);  // external clock
  EXPECT_EQ(r.prescaler(), 0);
  EXPECT_EQ(timer1_register("OCR1AL"), T1Reg::ocr1al);
  EXPECT_FALSE(timer1_register("OCR1BL"));
}

TEST(Timer1, SixteenBitWritesCommitOnTheLowByte) {
  Timer1Regs r;
  r.write(T1Reg::ocr1ah, 0x0b);
  EXPECT_EQ(r.ocr1a, 0);
  r.write(T1Reg::ocr1al, 0xb7);
  EXPECT_EQ(r.ocr1a, 0x0bb7);
}

namespace {
// Register writes at 16 MHz as simavr traces them, in 10 ns VCD ticks.
struct Bench {
  Timescale ts{10'000'000};
  ViolationLog log{0};
  RegisterCheck check{ts, 16e6, log};
  static Tick at_cycle(std::uint64_t c) { return static_cast<Tick>(c * 625 / 100); }
  void servo(std::uint16_t ocr) {
    check.write(0, T1Reg::icr1h, 39999 >> 8);
    check.write(0, T1Reg::icr1l, 39999 & 0xff);
    set_ocr(0, ocr);
    check.write(0, T1Reg::tccr1a, 0x82);
    check.write(0, T1Reg::tccr1b, 0x1a);
  }
  void set_ocr(std::uint64_t cycle, std::uint16_t ocr) {
    check.write(at_cycle(cycle), T1Reg::ocr1ah, static_cast<std::uint8_t>(ocr >> 8));
    check.write(at_cycle(cycle), T1Reg::ocr1al, static_cast<std::uint8_t>(ocr & 0xff));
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
  b.check.write(Bench::at_cycle(320000 + 92), T1Reg::tccr1b, 0x18);  // the work-around
  b.check.write(Bench::at_cycle(320000 + 94), T1Reg::tccr1b, 0x1a);
  b.pin(1, 3778 + 11);  // simavr: the new width at once, a little long
  b.pin(2, 3778);
  EXPECT_EQ(b.log.total(), 0u);
  EXPECT_EQ(b.check.artefacts(), 1u);
}
