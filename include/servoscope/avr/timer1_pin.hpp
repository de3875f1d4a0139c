// Timer1's OC1A pin, cycle by cycle, from the register writes firmware makes:
// what the real ATmega puts on the pin. Used to read firmware timer traces.
//   fast PWM (WGM 5 6 7 14 15)  set at BOTTOM, clear when TCNT1 passes OCR1A
//                               (COM1A=2; inverted for 3); OCR1A latched at BOTTOM
//   phase correct (1 2 3 10 11) and phase and frequency correct (8 9): clear on
//                               the match counting up, set counting down;
//                               OCR1A latched at TOP (PC) or BOTTOM (PFC)
//   normal and CTC (0 4 12)     toggle on the match (COM1A=1); OCR1A written at
//                               once, so a value below TCNT1 makes the counter
//                               run to 0xFFFF first (the CTC glitch)
// ICR1 is not buffered. Stopping the clock (CS12:0 = 0) freezes TCNT1; the
// prescaler's phase is taken to restart with the clock.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_AVR
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <functional>

#include "servoscope/avr/timer1.hpp"

namespace servoscope {

class Timer1Pin {
 public:
  // The model stops after this many pin changes (512 Ki pulses: 2.9 h of
  // 20 ms frames, past the 9223 s a capture may span at 50 Hz): registers
  // that toggle the pin every few cycles over a long trace would otherwise
  // take hours, and even 4 Mi changes took seconds under the sanitizers.
  static constexpr std::uint64_t kMaxChanges = 1u << 20;
  using Edge = std::function<void(std::uint64_t cycle, int level)>;
  explicit Timer1Pin(Edge out) : out_(std::move(out)) {}
  // 8-bit register writes in time order (16-bit ones as two, high byte first).
  void write(std::uint64_t cycle, T1Reg r, std::uint8_t v);
  void write16(std::uint64_t cycle, bool icr, std::uint16_t v);
  void run_until(std::uint64_t cycle);
  // The pin's level out of reset (low), before any write.
  void reset(std::uint64_t cycle) { set_pin(cycle, 0); }
  // kMaxChanges were reached at cycle exhausted_at(): the model has stopped.
  bool exhausted() const { return exhausted_; }
  std::uint64_t exhausted_at() const { return exhausted_at_; }

 private:
  void sync(std::uint64_t cycle);  // bring tcnt_ to `cycle` without passing an event
  void set_pin(std::uint64_t cycle, int level);
  std::uint32_t top() const;
  bool fast_pwm() const;
  bool phase_correct() const;

  Edge out_;
  Timer1Regs regs_;
  std::uint16_t ocr_latched_ = 0;
  bool running_ = false, down_ = false;
  std::uint32_t tcnt_ = 0;
  std::uint64_t base_ = 0;  // the cycle of tcnt_'s last tick
  int pin_ = -1;
  std::uint64_t changes_ = 0;  // pin changes so far
  bool exhausted_ = false;
  std::uint64_t exhausted_at_ = 0;
  // the last BOTTOM seen, to skip whole periods in which the pin cannot change
  struct Bottom {
    std::uint64_t cycle = 0, changes = 0;
    int pin = -1;
    std::uint32_t ocr = 0;
    bool down = false, valid = false;
  } bottom_;
};

}  // namespace servoscope
