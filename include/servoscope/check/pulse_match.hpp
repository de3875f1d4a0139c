// The heart of register-mismatch, for any chip: the pulses a model of the
// chip draws from the traced registers (the AVR's timers, RegisterCheck;
// the RP2040's PWM slices, PwmCheck), against the pulses the capture's pin
// shows. Each pin pulse is paired with the rebuilt pulse whose rise is
// nearest (within 1 ms); rebuilt pulses passed over, which never reached the
// pin, go to `missing`, for the chip's check to judge or excuse. It also
// keeps what the diagnosis needs: the widths' and frames' ratios (a wrong
// clock scales both), and how many mismatches are one count short.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <deque>
#include <functional>

#include "servoscope/base/time.hpp"
#include "servoscope/measure/pulse.hpp"

namespace servoscope {

class ViolationLog;

class PulseMatch {
 public:
  struct Rebuilt {
    Tick rise, fall;
    Tick since = -1;    // from the rebuilt pulse before (-1: the first)
    bool seen = false;  // a pulse of the pin was paired with it
  };
  using Missing = std::function<void(const Rebuilt&)>;
  PulseMatch(Timescale ts, Missing missing) : ts_(ts), missing_(std::move(missing)) {}

  // The rebuilt pin, edge by edge.
  void edge(Tick t, int level);

  struct Match {
    Femtos expected = 0;  // the rebuilt pulse's width (0: none near)
    bool mismatch = true;  // none near, or the widths differ by more than the tolerance
  };
  // Pairs a pin pulse with the rebuilt pulse nearest it (the caller has run
  // the model far enough); `tol`: ticks of tolerance.
  Match match(const Pulse& p, Tick tol);
  // A mismatch the chip's check blames on the pin (not an artefact it
  // knows): counted, and whether it is one count short of the rebuilt
  // pulse, give or take a CPU cycle and the capture's tick.
  void count_mismatch(const Pulse& p, const Match& m, Femtos count_fs, Femtos cycle_fs);
  // The capture ends: rebuilt pulses that fall by `until` and were never seen go to `missing`.
  void finish(Tick until);
  // A rebuilt pulse the pin lacked, which the chip's check does not excuse,
  // as the register-mismatch violation it is: at its rise, its width the
  // rebuilt one's, no pin width ('!').
  void log_missing(const Rebuilt& e, ViolationLog& log) const;

  std::uint64_t mismatched() const { return mismatched_; }
  std::uint64_t missing() const { return missing_count_; }  // rebuilt pulses the pin lacked
  bool all_one_count_short() const { return mismatched_ > 0 && one_count_short_ == mismatched_; }
  // When every paired pulse (three at least) is the same multiple of the
  // rebuilt width, far from 1, and so are the frames — a wrong clock, which
  // scales both — that multiple; else 0.
  double width_ratio() const;

 private:
  Timescale ts_;
  Missing missing_;
  std::deque<Rebuilt> rebuilt_;
  bool high_ = false;
  Tick rise_ = 0, last_rise_ = -1;  // the rebuilt pin's
  Tick pin_rise_ = -1;              // the capture's pin's last rise
  std::uint64_t mismatched_ = 0, one_count_short_ = 0, missing_count_ = 0;
  std::uint64_t ratios_ = 0;  // paired pulses
  double ratio_min_ = 0, ratio_max_ = 0;  // of pin width over rebuilt width
  std::uint64_t frame_ratios_ = 0;        // the same for the time since the rise before
  double frame_min_ = 0, frame_max_ = 0;
};

}  // namespace servoscope
