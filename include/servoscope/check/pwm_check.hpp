// The register-mismatch rule for an RP2040 PWM channel: the pin the real
// chip draws from the PWM_CHn_* and PWM_EN writes a capture traces (PwmPin,
// through PwmChipPin), against the GPIO the capture shows (PulseMatch pairs
// them; the tolerance is one count of the slice plus the capture's tick).
// A rebuilt pulse with no pulse on the pin fails ('!'), so a GPIO the
// emulator never drew does not pass. Pulses while the slice has never run,
// or counts on its B pin's input (DIVMODE gated or edge: a count the
// registers do not hold), are not judged. What an emulator is known to draw
// otherwise (docs/rp2040js.md) is named by the diagnosis:
//   - the first period after the slice starts left low, the pin raised only
//     at the counter's wrap (rp2040js 1.4.1, trailing-edge mode);
//   - phase-correct mode never raising the pin (rp2040js 1.4.1);
//   - in phase-correct mode, the wrap interrupt twice a period, at TOP and
//     at 0, where the chip raises it once, at 0: seen when the firmware
//     clears the slice's PWM_INTR bit more often than the slice wraps.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <deque>
#include <string>

#include "servoscope/check/checker.hpp"
#include "servoscope/check/chip_pin.hpp"
#include "servoscope/check/pulse_match.hpp"
#include "servoscope/measure/pulse.hpp"

namespace servoscope {

class PwmCheck {
 public:
  PwmCheck(Timescale ts, double clock_hz, PwmChannel ch, ViolationLog& log);
  // A write of the channel's slice register (or PWM_EN), in time order.
  void write(Tick t, PwmReg r, std::uint32_t v);
  void on_pulse(const Pulse& p, int state);
  // The capture ends at `end`: rebuilt pulses up to it that the pin never showed fail.
  void finish(Tick end);

  std::uint64_t judged() const { return judged_; }
  std::uint64_t not_running() const { return not_running_; }  // pin pulses while the slice had never run
  bool ever_ran() const { return ever_ran_; }
  bool gated() const { return chip_.pin().gated(); }
  bool exhausted() const { return chip_.exhausted(); }
  Tick exhausted_at() const { return chip_.exhausted_at(); }
  PwmChannel channel() const { return chip_.pin().channel(); }
  double width_ratio() const { return match_.width_ratio(); }
  // Why the pin may not follow the registers: an emulator's artefact it
  // matches (by where the rebuilt pulses it lacks lie), or a plain statement.
  std::string diagnosis() const;

 private:
  void missing(const PulseMatch::Rebuilt& e);
  Tick tolerance() const;

  Timescale ts_;
  ViolationLog& log_;
  PulseMatch match_;  // before chip_: its constructor draws the pin's reset level
  PwmChipPin chip_;
  std::deque<Tick> starts_;  // where the slice started in trailing-edge mode (the first period's rise)
  bool ever_ran_ = false, phase_ran_ = false;
  std::uint64_t judged_ = 0, not_running_ = 0;
  // rebuilt pulses the pin lacks: at a start (the first period), in phase-correct mode, elsewhere
  std::uint64_t first_period_missing_ = 0, phase_missing_ = 0, other_missing_ = 0;
  std::uint64_t pin_mismatches_ = 0;  // pin pulses unlike the rebuilt ones
  std::uint64_t phase_intr_clears_ = 0;  // writes of 1 to the slice's PWM_INTR bit in phase-correct mode
  std::uint64_t phase_wraps_ = 0;  // the chip's wraps while in phase-correct mode
  std::uint64_t wraps_at_phase_ = 0;  // the wrap count when phase-correct mode last began
};

}  // namespace servoscope
