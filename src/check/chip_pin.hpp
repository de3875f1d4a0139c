// Internal to the pipeline: the pin the real chip draws from the Timer1
// registers a capture traces (Timer1Pin, the model that reads timer traces),
// as level changes in the capture's ticks — what `check` judges when the
// simulator's own pin does not follow the registers (analysis.hpp).
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>

#include "servoscope/avr/timer1_pin.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope {

class ChipPin {
 public:
  using Out = std::function<void(Tick t, int level)>;
  ChipPin(Timescale ts, double clock_hz, Out out)
      : ts_(ts), fs_per_cycle_(1e15 / clock_hz), out_(std::move(out)),
        pin_([this](std::uint64_t cycle, int level) { out_(tick_of(cycle), level); }) {
    pin_.reset(0);
  }
  // Runs the pin up to `t` (its edges before the write come first), then writes.
  void write(Tick t, T1Reg r, std::uint8_t v) { pin_.write(cycle_of(t), r, v); }
  void run_until(Tick t) { pin_.run_until(cycle_of(t)); }
  bool exhausted() const { return pin_.exhausted(); }

 private:
  std::uint64_t cycle_of(Tick t) const {
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(t) * static_cast<double>(ts_.fs_per_tick) / fs_per_cycle_));
  }
  Tick tick_of(std::uint64_t cycle) const {
    return std::llround(static_cast<double>(cycle) * fs_per_cycle_ / static_cast<double>(ts_.fs_per_tick));
  }
  Timescale ts_;
  double fs_per_cycle_;
  Out out_;
  Timer1Pin pin_;
};

}  // namespace servoscope
