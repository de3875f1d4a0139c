// ATmega Timer1 as its datasheet describes it, enough to say what width a
// pulse on OC1A must have given the registers the firmware wrote: the
// register-mismatch rule, which shows simavr 1.6's mode-14 bug at once.
//
//   mode (WGM13:0)       width of the OC1A high time, in timer ticks
//   5 6 7 14 15 fast PWM COM1A=2: OCR1A + 1 (set at BOTTOM, clear after the
//                        match); COM1A=3: TOP − OCR1A; OCR1A latched at BOTTOM
//   1 2 3 10 11 phase    COM1A=2: 2 × OCR1A; COM1A=3: 2 × (TOP − OCR1A);
//   8 9 PFC              OCR1A latched at TOP (phase correct) or BOTTOM (PFC)
//   0 4 12 normal/CTC    COM1A=1 (toggle): TOP + 1; OCR1A not buffered
// A timer tick is 1, 8, 64, 256 or 1024 CPU cycles (CS12:0); external clocks
// and COM1A=0 (pin disconnected) give no expectation.
//
// Not modelled yet: the pin itself cycle by cycle (CTC glitches when OCR1A
// is written below TCNT1, the phase of the prescaler), which a timer-trace
// reconstruction needs.
#pragma once
#include <cstdint>
#include <deque>
#include <optional>
#include <string_view>
#include <utility>

#include "servoscope/time.hpp"

namespace servoscope {

enum class T1Reg : std::uint8_t { tccr1a, tccr1b, ocr1al, ocr1ah, icr1l, icr1h };
std::optional<T1Reg> timer1_register(std::string_view name);  // simavr's trace names

struct Timer1Regs {
  std::uint8_t tccr1a = 0, tccr1b = 0;
  std::uint16_t ocr1a = 0, icr1 = 0;
  std::uint8_t ocr1ah_temp = 0, icr1h_temp = 0;  // the high byte waits for the low byte write
  int wgm() const { return ((tccr1b >> 3) & 3) << 2 | (tccr1a & 3); }
  int com1a() const { return (tccr1a >> 6) & 3; }
  int prescaler() const;  // CPU cycles per tick, 0 when stopped or external
  void write(T1Reg r, std::uint8_t v);
  // The OC1A high time these registers make, in CPU cycles; nullopt when they
  // make no pulse or the mode is not one the model knows.
  std::optional<std::int64_t> high_cycles() const;
};

// Register values over time, kept back to the oldest pulse still to judge.
class Timer1History {
 public:
  void write(Tick t, T1Reg r, std::uint8_t v);
  const Timer1Regs& at(Tick t) const;
  // A write that stopped and restarted the clock (simavr work-around) in (a, b].
  bool restarted_within(Tick a, Tick b) const;
  void forget_before(Tick t);
  const Timer1Regs& now() const { return h_.empty() ? reset_ : h_.back().second; }

 private:
  Timer1Regs reset_;
  std::deque<std::pair<Tick, Timer1Regs>> h_;
  std::deque<Tick> restarts_;
};

}  // namespace servoscope
