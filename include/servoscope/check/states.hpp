// Checking pulses against the Para-analyzer state in force.
//
// A pulse belongs to the state in force at its rising edge. State 0 is "no
// decision": its pulses are held to the manufacturer's limits only. A state
// change opens a latency window of `latency_periods` nominal frames: the
// pulse in progress at the change (rise before it, fall after) and the pulses
// that start inside the window are held to the manufacturer's limits only.
//   state-width    after the window, a pulse outside its state's window
//   state-latency  no pulse inside the window reached the new state's window
//                  (judged once the window has passed; a state that ends
//                  sooner is not judged)
//   para-state     after the window, the logged state differs from the one
//                  the Para-analyzer gives for the sensors (one violation per
//                  run of disagreeing pulses)
// With inferred states (no state source) each pulse is classified to the
// state whose window holds it, nearest width first; a pulse in no window is
// a state-width violation with no state.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <array>
#include <deque>
#include <utility>

#include "servoscope/check/checker.hpp"
#include "servoscope/measure/pulse.hpp"
#include "servoscope/check/spec.hpp"

namespace servoscope {

// The state in force over time, kept only back to the oldest pulse still to
// be judged (the detector hands a pulse over one period after its rise).
class StateTracker {
 public:
  void change(Tick t, int state);  // in time order; an unchanged state is ignored
  int at(Tick t) const;            // 0 before the first change
  Tick since(Tick t) const;        // when the state in force at t began; kNever before any
  bool changed_within(Tick a, Tick b) const;  // a change in (a, b]
  void forget_before(Tick t);
  static constexpr Tick kNever = INT64_MIN / 2;

 private:
  std::deque<std::pair<Tick, int>> h_;
};

class StateChecker {
 public:
  StateChecker(const Spec& spec, Timescale ts, ViolationLog& log);
  // `logged`: the state source (null when inferring); `expected`: the
  // Para-analyzer's state from a sensor log, when para-state is checked.
  // Returns the state the pulse is counted in (-1: none).
  int on_pulse(const Pulse& p, const StateTracker* logged, const StateTracker* expected);
  void end(Tick end);
  // Widths by state of the pulses judged against their state's window, and
  // of those only held to the manufacturer's limits (in a latency window, or
  // in progress at a change): kept apart so a table never shows a settling
  // pulse's width beside a "pass" it was not judged for.
  const std::array<DurationStats, 13>& widths() const { return widths_; }
  const std::array<DurationStats, 13>& settling() const { return settling_; }

 private:
  struct Window {
    Tick lo, hi;
  };
  void close_latency(Tick now);

  const Spec& spec_;
  ViolationLog& log_;
  std::array<std::optional<Window>, 13> windows_;  // in ticks, per state id
  std::array<DurationStats, 13> widths_, settling_;
  Femtos latency_fs_ = 0;
  Tick latency_ = 0;
  // the state change whose latency is being judged
  Tick change_at_ = StateTracker::kNever;
  int change_state_ = 0;
  bool change_met_ = true;
  std::uint32_t change_line_ = 0;
  bool disagreeing_ = false;
};

}  // namespace servoscope
