// One compare output pin (OC1A, OC1B, OC0A/B, OC2A/B, the ATmega8's OC2),
// cycle by cycle, from the register writes firmware makes: what the real
// ATmega puts on the pin. Used to read firmware timer traces, to judge
// simavr's pin (register-mismatch) and to rebuild the chip's pin.
//   fast PWM      set at BOTTOM, clear when TCNT passes OCRnx (COM = 10;
//                 inverted for 11); OCRnx latched at BOTTOM
//   phase correct clear on the match counting up, set counting down (10);
//   and phase and OCRnx latched at TOP (phase correct) or BOTTOM (phase and
//   frequency      frequency correct); never changed at BOTTOM
//   correct
//   normal, CTC   toggle (01), clear (10) or set (11) on the match; OCRnx
//                 written at once, so a value below TCNT makes the counter
//                 run to MAX first (the CTC glitch)
//   COM = 01 in a PWM mode toggles OCnA where the datasheet says so (TOP =
//   OCRnA or ICR1), else the pin is the port's.
// ICR1 is not buffered. Stopping the clock (CS = 0) freezes TCNT; the
// prescaler's phase is taken to restart with the clock.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_AVR
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <functional>

#include "servoscope/avr/timer.hpp"
#include "servoscope/base/change_budget.hpp"

namespace servoscope {

class TimerPin {
 public:
  // The model's budget of pin changes (base/change_budget.hpp): past the
  // free ones, one per 8192 cycles (a 50 Hz servo changes its pin once per
  // 10 ms: 160 000 cycles at 16 MHz, 10 000 at 1 MHz).
  static constexpr std::uint64_t kCyclesPerChange = 1u << 13;
  using Edge = std::function<void(std::uint64_t cycle, int level)>;
  TimerPin(CompareOutput out, Edge e)
      : out_(out), edge_(std::move(e)), regs_(out.timer, out.layout), mode_(regs_.mode()) {}
  // 8-bit register writes in time order (16-bit ones as two, high byte first).
  void write(std::uint64_t cycle, TimerReg r, std::uint8_t v);
  // A 16-bit register (`low` is its low byte: ocr_a_l, ocr_b_l, icr_l) written at once.
  void write16(std::uint64_t cycle, TimerReg low, std::uint16_t v);
  void run_until(std::uint64_t cycle);
  // The pin's level out of reset (low), before any write.
  void reset(std::uint64_t cycle) { set_pin(cycle, 0); }
  // The budget ran out (at budget().exhausted_at()): the model has stopped.
  bool exhausted() const { return budget_.exhausted(); }
  const ChangeBudget& budget() const { return budget_; }
  const TimerRegs& regs() const { return regs_; }
  CompareOutput output() const { return out_; }

 private:
  void sync(std::uint64_t cycle);  // bring tcnt_ to `cycle` without passing an event
  void set_pin(std::uint64_t cycle, int level);
  void on_match(std::uint64_t cycle);  // what the COM bits do at a compare match
  std::uint32_t top() const;
  std::uint32_t compare() const;  // the unit's compare value in force
  void latch() { latched_[0] = regs_.ocr[0], latched_[1] = regs_.ocr[1]; }

  CompareOutput out_;
  Edge edge_;
  TimerRegs regs_;
  TimerMode mode_;  // regs_.mode(), kept in step with the control registers
  std::uint16_t latched_[2] = {0, 0};  // OCRnA, OCRnB as the double buffer holds them
  bool running_ = false, down_ = false;
  std::uint32_t tcnt_ = 0;
  std::uint64_t base_ = 0;  // the cycle of tcnt_'s last tick
  int pin_ = -1;
  ChangeBudget budget_{kCyclesPerChange};  // and the pin's changes so far
  // the last BOTTOM seen, to skip whole periods in which the pin cannot change
  struct Bottom {
    std::uint64_t cycle = 0, changes = 0;
    int pin = -1;
    std::uint32_t ocr = 0, top = 0;
    bool down = false, valid = false;
  } bottom_;
};

}  // namespace servoscope
