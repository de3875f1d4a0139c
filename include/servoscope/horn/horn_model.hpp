// From the pulse train to the horn's angle over time: a model, which
// predicts what the servo does and measures nothing (docs/servo-model.md).
//
// Each pulse the electronics accept is a command, its angle given by the
// servo's map and latched at the pulse's fall; it takes effect `dead_time`
// later. The servo drives only while the command is more than the deadband
// from the horn; it then drives the horn to the command (clamped to the
// mechanical stops) at its no-load speed. A command past a stop leaves the
// horn pressing on it: the motor stalls. The motion is exact and piecewise
// linear, emitted as segments in time order, in the capture's ticks.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_HORN
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <deque>
#include <utility>

#include "servoscope/horn/servo.hpp"
#include "servoscope/measure/pulse.hpp"

namespace servoscope {

// One stretch of the horn's motion: linear from `a` at `from` to `b` at `to`.
struct HornSegment {
  Tick from = 0, to = 0;
  double a = 0, b = 0;
  double command = 0;     // the command in force, unclamped (past a stop: the horn presses)
  bool pressing = false;  // at a stop, the command past it by more than the deadband
  bool moving() const { return a != b; }
};

class HornSink {
 public:
  virtual ~HornSink() = default;
  virtual void on_segment(const HornSegment& s) = 0;
  // A command takes effect at `at`: `command` as the pulse asks, unclamped.
  virtual void on_command(Tick /*at*/, double /*command*/) {}
};

class HornModel {
 public:
  HornModel(const ServoSpec& servo, Timescale ts, HornSink& sink);
  // In time order of the pulses' rises (as PulseDetector gives them).
  void on_pulse(const Pulse& p);
  // A command in degrees known at `at` (a Dynamixel goal write's end), in
  // time order; it takes effect after the dead time, as a pulse's does.
  void command(Tick at, double deg);
  // The motion up to `t`, with every command due by then (a loop that
  // asks where the horn is now, scripts/corridor); no earlier time may
  // follow. The commands due later stay pending.
  void run_to(Tick t);
  // The capture ends: the commands still pending and the motion up to `end`.
  void finish(Tick end);
  bool started() const { return started_; }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t ignored() const { return ignored_; }  // pulses outside the accepted range
  Tick first() const { return first_; }               // when the first command took effect

  // Most commands waiting out the dead time; a denser train (glitches of a
  // few ns under a long dead time) folds into the newest, in constant memory.
  static constexpr std::size_t kMaxPending = 4096;

 private:
  void advance(Tick t);
  void apply(Tick t, double command);
  void emit(Tick to, double b);

  const ServoSpec& servo_;
  HornSink& sink_;
  double rate_;        // degrees per tick
  double deadband_;    // degrees
  Tick dead_ticks_;
  Tick accept_lo_, accept_hi_;  // the accepted widths, in ticks
  Femtos fs_per_tick_;
  bool started_ = false;
  Tick t_ = 0, first_ = 0;
  double theta_ = 0, target_ = 0, command_ = 0;
  std::deque<std::pair<Tick, double>> pending_;  // (takes effect at, command), in time order
  std::uint64_t commands_ = 0, ignored_ = 0;
};

}  // namespace servoscope
