#include <cmath>

#include "servoscope/measure/pulse.hpp"

namespace servoscope {

void PulseDetector::flush() {
  if (pending_) {
    sink_.on_pulse(last_);
    pending_ = false;
  }
}

void PulseDetector::level(Tick t, Value v, std::uint32_t line) {
  State next = State::unknown;
  if (v.known) next = ((v.bits & 1u) != 0) == (polarity_ == Polarity::high) ? State::active : State::idle;
  if (next == state_ || (next == State::active && state_ == State::active_untimed)) return;
  switch (next) {
    case State::active:
      if (state_ == State::idle) {
        if (pending_) {
          last_.period = t - last_.rise;
          flush();
        }
        rise_ = t;
        rise_line_ = line;
        state_ = State::active;
      } else {  // from unknown: the rise time is not an edge
        flush();
        state_ = State::active_untimed;
      }
      return;
    case State::idle:
      if (state_ == State::active) {
        last_ = Pulse{rise_, t, -1, rise_line_, line};
        pending_ = true;
      }
      state_ = State::idle;
      return;
    default:
      flush();
      state_ = State::unknown;
      return;
  }
}

void PulseDetector::finish() { flush(); }

void DurationStats::add(Tick d) {
  if (n_ == 0) {
    min_ = max_ = d;
  } else {
    if (d < min_) min_ = d;
    if (d > max_) max_ = d;
  }
  ++n_;
  const double x = static_cast<double>(d);
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(n_);
  m2_ += delta * (x - mean_);
}

double DurationStats::stddev() const { return n_ > 0 ? std::sqrt(m2_ / static_cast<double>(n_)) : 0.0; }

}  // namespace servoscope
