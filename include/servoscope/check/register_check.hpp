// The register-mismatch rule: the OC1A waveform the real chip makes from the
// Timer1 registers a capture traces (simavr's OCR1AL/H, ICR1L/H, TCCR1A/B),
// rebuilt with Timer1Pin, against the pin the capture shows — when that pin
// is OC1A (the pipeline decides). A pulse fails when its width differs from
// the rebuilt pulse nearest to it by more than one timer tick plus the
// capture's own tick, or when the registers make no pulse near it; a
// rebuilt pulse with no pulse on the pin near it fails too (relation '!'),
// so a pin the simulator never drew does not pass. Pulses while COM1A is 00
// are not judged: OC1A is then disconnected and the pin a port bit that
// software drives. Pulses in frames where the firmware stopped and restarted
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
#include "servoscope/measure/pulse.hpp"
#include "servoscope/avr/timer1_pin.hpp"

namespace servoscope {

class RegisterCheck {
 public:
  RegisterCheck(Timescale ts, double clock_hz, ViolationLog& log);
  void write(Tick t, T1Reg r, std::uint8_t v);
  void on_pulse(const Pulse& p, int state);
  // The capture ends at `end`: rebuilt pulses up to it that the pin never showed fail.
  void finish(Tick end);
  std::uint64_t artefacts() const { return artefacts_; }
  std::uint64_t judged() const { return judged_; }
  std::uint64_t disconnected() const { return disconnected_; }  // pulses while COM1A = 00
  bool tccr1a_written() const { return tccr1a_written_; }
  // When every judged pulse (three at least) is the same multiple of the
  // registers' width, far from 1 — a wrong clock — that multiple; else 0.
  double width_ratio() const;
  // Why the simulator's pin may not follow the registers, from the order and
  // the mode of the writes (simavr 1.6's known artefacts, docs/simavr.md),
  // with the work-around; a plain statement when none of them applies.
  std::string diagnosis() const;
  // The pin model stopped (Timer1Pin::kMaxChanges); later pulses are not judged.
  bool exhausted() const { return pin_.exhausted(); }
  Tick exhausted_at() const { return tick_of(pin_.exhausted_at()); }

 private:
  std::uint64_t cycle_of(Tick t) const;
  Tick tick_of(std::uint64_t cycle) const;

  Timescale ts_;
  double fs_per_cycle_;
  ViolationLog& log_;
  Timer1Pin pin_;
  Timer1Regs regs_;  // as written, for the prescaler and the restarts
  struct Expected {
    Tick rise, fall;
    bool seen = false;  // a pulse of the pin was matched with it
  };
  void missing(const Expected& e);
  std::deque<Expected> expected_;
  bool high_ = false;
  Tick rise_ = 0;
  std::deque<Tick> restarts_;  // where the work-around stopped the clock to restart it
  Tick stopped_at_ = -1;
  bool started_ = false, icr_late_ = false;
  int phase_correct_mode_ = -1;              // a phase-correct mode the clock ran in
  std::uint64_t ocr_while_running_ = 0;      // OCR1A writes in mode 14 with the clock running
  std::uint64_t restarts_total_ = 0;
  // A stop and a start this close are the work-around (two writes of TCCR1B:
  // a few cycles; 256 leaves room for an interrupt in between).
  static constexpr std::uint64_t kRestartCycles = 256;
  std::uint64_t artefacts_ = 0, judged_ = 0, disconnected_ = 0;
  std::uint64_t ratios_ = 0;            // judged pulses with a rebuilt one beside them
  double ratio_min_ = 0, ratio_max_ = 0;  // of pin width over register width
  bool tccr1a_written_ = false;
};

}  // namespace servoscope
