// The pin the real chip draws from the timer registers a capture traces,
// as level changes in the capture's ticks: what `check` judges when the
// simulator's own pin does not follow the registers (analysis.hpp), and what
// register-mismatch compares the simulator's pin with. One per chip model:
// ChipPin for an AVR compare output (TimerPin), PwmChipPin for an RP2040
// PWM channel (PwmPin); CycleClock turns the capture's ticks into the
// chip's clock cycles and back for both.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <cmath>
#include <cstdint>
#include <functional>

#include "servoscope/avr/timer_pin.hpp"
#include "servoscope/base/time.hpp"
#include "servoscope/rp2040/pwm.hpp"

namespace servoscope {

struct CycleClock {
  CycleClock(Timescale ts, double clock_hz) : ts_(ts), fs_per_cycle_(1e15 / clock_hz) {}
  double fs_per_cycle() const { return fs_per_cycle_; }
  std::uint64_t cycle_of(Tick t) const {
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(t) * static_cast<double>(ts_.fs_per_tick) / fs_per_cycle_));
  }
  Tick tick_of(std::uint64_t cycle) const {
    return std::llround(static_cast<double>(cycle) * fs_per_cycle_ / static_cast<double>(ts_.fs_per_tick));
  }

 private:
  Timescale ts_;
  double fs_per_cycle_;
};

// A chip model's pin (`Model`: TimerPin, PwmPin) in the capture's ticks:
// writes and runs at the tick's cycle, its edges at the cycle's tick.
template <class Model>
class ClockedPin : public CycleClock {
 public:
  using Out = std::function<void(Tick t, int level)>;
  template <class Which>  // the pin modelled: a CompareOutput, a PwmChannel
  ClockedPin(Timescale ts, double clock_hz, Which which, Out out)
      : CycleClock(ts, clock_hz), out_(std::move(out)),
        pin_(which, [this](std::uint64_t cycle, int level) { out_(tick_of(cycle), level); }) {
    pin_.reset(0);
  }
  // Runs the pin up to `t` (its edges before the write come first), then writes.
  template <class Reg, class Value>
  void write(Tick t, Reg r, Value v) {
    pin_.write(cycle_of(t), r, v);
  }
  void run_until(Tick t) { pin_.run_until(cycle_of(t)); }
  bool exhausted() const { return pin_.exhausted(); }
  Tick exhausted_at() const { return tick_of(pin_.budget().exhausted_at()); }
  const Model& pin() const { return pin_; }

 private:
  Out out_;
  Model pin_;
};

using ChipPin = ClockedPin<TimerPin>;
using PwmChipPin = ClockedPin<PwmPin>;

}  // namespace servoscope
