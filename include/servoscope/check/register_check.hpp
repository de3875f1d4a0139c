// The register-mismatch rule: the waveform the real chip puts on a compare
// output (OC1A, OC1B, OC0A/B, OC2A/B, OC2) from the timer registers a
// capture traces (simavr's OCR1AL/H, ICR1L/H, TCCR1A/B, OCR2A…), rebuilt with
// ChipPin, against the pin the capture shows — when that pin is the compare
// output (the pipeline decides). A pulse fails when its width differs from
// the rebuilt pulse nearest to it by more than one timer tick plus the
// capture's own tick, or when the registers make no pulse near it; a
// rebuilt pulse with no pulse on the pin near it fails too (relation '!'),
// so a pin the simulator never drew does not pass. Pulses while the COM bits
// disconnect the output are not judged: the pin is then a port bit that
// software drives; nor are those in a mode whose TOP register the capture
// does not trace. Pulses in frames where the firmware stopped and restarted
// the clock (its work-around for simavr 1.6's mode-14 bug, which makes simavr
// apply the new width one frame early and a few µs long) are counted as
// simulator artefacts, not judged.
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

class RegisterCheck {
 public:
  // `icr_traced`, `ocra_traced`: whether the capture traces the registers
  // that are TOP in some modes (ICR1, OCRnA).
  RegisterCheck(Timescale ts, double clock_hz, CompareOutput pin, ViolationLog& log, bool icr_traced = true,
                bool ocra_traced = true);
  void write(Tick t, TimerReg r, std::uint8_t v);
  void on_pulse(const Pulse& p, int state);
  // The capture ends at `end`: rebuilt pulses up to it that the pin never showed fail.
  void finish(Tick end);
  std::uint64_t artefacts() const { return artefacts_; }
  std::uint64_t judged() const { return judged_; }
  std::uint64_t disconnected() const { return disconnected_; }  // pulses while the COM bits disconnect the pin
  std::uint64_t untraced_top() const { return untraced_top_; }  // pulses in a mode whose TOP is not traced
  bool control_written() const { return control_written_; }     // TCCRnA (TCCR2) was written
  // Every judged pulse the same multiple of the registers' width, and the
  // frames too: a wrong clock (PulseMatch::width_ratio); else 0.
  double width_ratio() const { return match_.width_ratio(); }
  // Why the simulator's pin may not follow the registers, from the order and
  // the mode of the writes (simavr 1.6's known artefacts, docs/simavr.md),
  // with the work-around; a plain statement when none of them applies.
  std::string diagnosis() const;
  // The pin model stopped (its ChangeBudget ran out); later pulses are not judged.
  bool exhausted() const { return chip_.exhausted(); }
  Tick exhausted_at() const { return chip_.exhausted_at(); }
  CompareOutput pin() const { return chip_.pin().output(); }
  // "COM1A", "COM2": the bits that connect the pin, for messages.
  std::string com_bits() const { return "COM" + pin().name().substr(2); }
  std::string top_register() const;  // the untraced TOP register's name, when untraced_top() > 0

 private:
  bool top_untraced() const;
  // What the registers said of the pin from a tick on. A pulse is reported
  // at the next rise (or the capture's end), when the registers may have
  // moved on — firmware that stops by clearing TCCR2 — so it is judged by
  // the registers in force at its own rise.
  struct Connection {
    Tick from;
    bool drives, top_untraced;
  };
  std::deque<Connection> connection_{{INT64_MIN, false, false}};

  Timescale ts_;
  ViolationLog& log_;
  void missing(const PulseMatch::Rebuilt& e);
  // the chip's pulses against the pin's, filled by chip_'s edges (so
  // declared before it: its constructor draws the pin's reset level)
  PulseMatch match_;
  ChipPin chip_;
  TimerRegs regs_;  // as written, for the prescaler and the restarts
  bool icr_traced_, ocra_traced_;
  std::deque<Tick> restarts_;  // where the work-around stopped the clock to restart it
  std::deque<Tick> starts_;    // where the clock started (a first frame a simulator may leave empty)
  int running_prescaler_ = 0;  // the last prescaler the clock ran at
  std::uint64_t first_frame_missing_ = 0, other_missing_ = 0;  // rebuilt pulses the pin lacks: as the clock starts, elsewhere
  Tick stopped_at_ = -1;
  bool icr_late_ = false;
  int phase_correct_mode_ = -1;              // a phase-correct mode the clock ran in
  std::uint64_t ocr_while_running_ = 0;      // OCR1A writes in mode 14 with the clock running
  std::uint64_t restarts_total_ = 0;
  // A stop and a start this close are the work-around (two writes of TCCR1B:
  // a few cycles; 256 leaves room for an interrupt in between).
  static constexpr std::uint64_t kRestartCycles = 256;
  std::uint64_t artefacts_ = 0, judged_ = 0, disconnected_ = 0, untraced_top_ = 0;
  bool control_written_ = false;
};

}  // namespace servoscope
