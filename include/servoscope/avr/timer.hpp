// The ATmega timers' registers as firmware writes them, and the compare
// outputs they drive; timer_pin.hpp turns them into a pin's waveform.
// Modelled (datasheets of the ATmega48/88/168/328P, 640/1280/2560, ATmega8):
//   Timer1, 16 bits (t16): TCCR1A/B, OCR1A/B (L and H), ICR1 — OC1A, OC1B
//   Timer0 and Timer2, 8 bits (t8): TCCRnA/B, OCRnA/B — OC0A/B, OC2A/B
//   the ATmega8's Timer2 (t8_single): TCCR2, OCR2 — OC2
// The names are simavr's trace names (the registers' own).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_AVR
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace servoscope {

enum class TimerLayout : std::uint8_t { t16, t8, t8_single };
enum class TimerReg : std::uint8_t { ctrl_a, ctrl_b, ocr_a_l, ocr_a_h, ocr_b_l, ocr_b_h, icr_l, icr_h };

// A register of one timer, by name ("OCR1BL", "TCCR2", "OCR0A").
struct TimerRegister {
  int timer = 1;
  TimerLayout layout = TimerLayout::t16;
  TimerReg reg = TimerReg::ctrl_a;
  bool operator==(const TimerRegister&) const = default;
};
std::optional<TimerRegister> timer_register(std::string_view name);
std::string register_name(int timer, TimerLayout layout, TimerReg reg);

// A compare output pin: OC1A is {1, 0, t16}, OC2B {2, 1, t8}, the ATmega8's OC2 {2, 0, t8_single}.
struct CompareOutput {
  int timer = 1;
  int unit = 0;  // 0 = A, 1 = B
  TimerLayout layout = TimerLayout::t16;
  std::string name() const;
  // The registers without which the pin cannot be rebuilt: the control
  // registers and the unit's compare register (both bytes of a 16-bit one).
  // TOP's register (ICR1, OCRnA) is needed only in the modes that use it.
  std::vector<TimerReg> needed() const;
  bool operator==(const CompareOutput&) const = default;
};
inline constexpr CompareOutput kOC1A{1, 0, TimerLayout::t16};
// "OC1A", "oc2b", "OC2"; nullopt for a name that is no modelled compare output.
std::optional<CompareOutput> compare_output(std::string_view pin);

enum class Waveform : std::uint8_t { normal, ctc, fast, phase, phase_freq, reserved };
enum class TopFrom : std::uint8_t { fixed, icr, ocra };
struct TimerMode {
  Waveform wave = Waveform::normal;
  TopFrom top = TopFrom::fixed;
  std::uint16_t fixed_top = 0xffff;
  bool pwm() const { return wave == Waveform::fast || wave == Waveform::phase || wave == Waveform::phase_freq; }
  bool phase_correct() const { return wave == Waveform::phase || wave == Waveform::phase_freq; }
};

struct TimerRegs {
  int timer = 1;
  TimerLayout layout = TimerLayout::t16;
  std::uint8_t ctrl_a = 0, ctrl_b = 0;  // TCCRnA, TCCRnB; TCCR2 in ctrl_a (t8_single)
  std::uint16_t ocr[2] = {0, 0}, icr = 0;
  // The high byte of a 16-bit register waits for the low byte's write. The
  // chip has one TEMP for all of them; one per register gives each its own
  // high byte even when a trace leaves a write of an unchanged byte out.
  std::uint8_t high[3] = {0, 0, 0};  // OCRnA, OCRnB, ICRn

  TimerRegs() = default;
  TimerRegs(int t, TimerLayout l) : timer(t), layout(l) {}
  int wgm() const;  // the waveform generation mode's number, as the datasheet's tables give it
  TimerMode mode() const;
  int com(int unit) const;
  int prescaler() const;  // CPU cycles per tick, 0 when stopped or clocked externally
  std::uint32_t max() const { return layout == TimerLayout::t16 ? 0xffff : 0xff; }
  // The COM bits connect the unit's output in this mode (00, or 01 where the
  // datasheet gives "normal port operation", leave the pin to its port bit).
  bool drives(int unit) const;
  // COM = 01 toggles the output on the compare match in this PWM mode.
  bool toggles(int unit) const;
  TimerReg clock_register() const { return layout == TimerLayout::t8_single ? TimerReg::ctrl_a : TimerReg::ctrl_b; }
  void write(TimerReg r, std::uint8_t v);
};

}  // namespace servoscope
