// The register-mismatch rule: the OC1A waveform the real chip makes from the
// Timer1 registers a capture traces (simavr's OCR1AL/H, ICR1L/H, TCCR1A/B),
// rebuilt with Timer1Pin, against the pin the capture shows. A pulse fails
// when its width differs from the rebuilt pulse nearest to it by more than
// one timer tick plus the capture's own tick, or when the registers make no
// pulse near it. Pulses in frames where the firmware stopped and restarted
// the clock (its work-around for simavr 1.6's mode-14 bug, which makes simavr
// apply the new width one frame early and a few µs long) are counted as
// simulator artefacts, not judged.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <deque>

#include "servoscope/check/checker.hpp"
#include "servoscope/measure/pulse.hpp"
#include "servoscope/avr/timer1_pin.hpp"

namespace servoscope {

class RegisterCheck {
 public:
  RegisterCheck(Timescale ts, double clock_hz, ViolationLog& log);
  void write(Tick t, T1Reg r, std::uint8_t v);
  void on_pulse(const Pulse& p, int state);
  std::uint64_t artefacts() const { return artefacts_; }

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
  };
  std::deque<Expected> expected_;
  bool high_ = false;
  Tick rise_ = 0;
  std::deque<Tick> restarts_;
  std::uint64_t artefacts_ = 0;
};

}  // namespace servoscope
