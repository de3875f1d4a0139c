#include "servoscope/check/checker.hpp"

namespace servoscope {

std::string_view rule_name(Rule r) {
  switch (r) {
    case Rule::signal: return "signal";
    case Rule::pulse_width: return "pulse-width";
    case Rule::period: return "period";
    case Rule::frame_gap: return "frame-gap";
    case Rule::end_dwell: return "end-dwell";
    case Rule::state_width: return "state-width";
    case Rule::state_latency: return "state-latency";
    case Rule::para_state: return "para-state";
    case Rule::register_mismatch: return "register-mismatch";
    case Rule::stall: return "stall";
    case Rule::reach: return "reach";
    case Rule::buzz: return "buzz";
    case Rule::collision: return "collision";
    case Rule::clearance: return "clearance";
    case Rule::progress: return "progress";
  }
  return "?";
}

void ViolationLog::add(const Violation& v) {
  if (cap_ == 0 || counts_[static_cast<std::size_t>(v.rule)] < cap_) kept_.push_back(v);
  ++counts_[static_cast<std::size_t>(v.rule)];
  if (v.state >= 0 && v.state <= 12) ++by_state_[static_cast<std::size_t>(v.state)][static_cast<std::size_t>(v.rule)];
  if (observer_) observer_(v);
}

std::uint64_t ViolationLog::count_in_state(int s) const {
  std::uint64_t n = 0;
  for (auto c : by_state_[static_cast<std::size_t>(s)]) n += c;
  return n;
}

std::uint64_t ViolationLog::total() const {
  std::uint64_t n = 0;
  for (auto c : counts_) n += c;
  return n;
}

Checker::Checker(const Spec& spec, Timescale ts, ViolationLog& log)
    : spec_(spec),
      log_(log),
      width_lo_(ts.ceil_ticks(spec.pulse_min - spec.tolerance)),
      width_hi_(ts.floor_ticks(spec.pulse_max + spec.tolerance)) {
  enabled_[static_cast<std::size_t>(Rule::signal)] = true;
  enabled_[static_cast<std::size_t>(Rule::pulse_width)] = true;
  enabled_[static_cast<std::size_t>(Rule::period)] = spec.has_period;
  enabled_[static_cast<std::size_t>(Rule::frame_gap)] = spec.has_gap;
  // with [servo], end-dwell is judged on the horn's angle (horn_stage.hpp)
  enabled_[static_cast<std::size_t>(Rule::end_dwell)] = spec.has_end_dwell && !spec.servo;
  if (spec.has_period) {
    period_lo_ = ts.ceil_ticks(spec.period_min);
    period_hi_ = ts.floor_ticks(spec.period_max);
  }
  if (spec.has_gap) gap_ = ts.floor_ticks(spec.max_gap);
  if (enabled(Rule::end_dwell)) {
    const Femtos z = spec.end_zone_width();
    zone_lo_ = ts.floor_ticks(spec.pulse_min + z);
    zone_hi_ = ts.ceil_ticks(spec.pulse_max - z);
    dwell_ = ts.floor_ticks(spec.max_dwell);
  }
}

void Checker::close_run(Tick end) {
  if (run_end_ != 0 && end - run_start_ > dwell_)
    log_.add({Rule::end_dwell, run_start_, end - run_start_, spec_.max_dwell, '>', run_line_, run_state_});
  run_end_ = 0;
}

void Checker::on_pulse(const Pulse& p) {
  ++pulses_;
  const Tick w = p.width();
  if (w < width_lo_) log_.add({Rule::pulse_width, p.rise, w, spec_.pulse_min - spec_.tolerance, '<', p.line, state_});
  else if (w > width_hi_) log_.add({Rule::pulse_width, p.rise, w, spec_.pulse_max + spec_.tolerance, '>', p.line, state_});

  const Tick from = have_rise_ ? last_rise_ : start_;
  const bool gap = spec_.has_gap && p.rise - from > gap_;
  if (gap)
    log_.add({Rule::frame_gap, from, p.rise - from, spec_.max_gap, '>', have_rise_ ? last_line_ : p.line,
              have_rise_ ? last_state_ : state_});

  if (spec_.has_period && p.period >= 0 && !(spec_.has_gap && p.period > gap_)) {
    if (p.period < period_lo_) log_.add({Rule::period, p.rise, p.period, spec_.period_min, '<', p.line, state_});
    else if (p.period > period_hi_) log_.add({Rule::period, p.rise, p.period, spec_.period_max, '>', p.line, state_});
  }

  if (enabled(Rule::end_dwell)) {
    if (gap) close_run(run_last_fall_);
    const int zone = w <= zone_lo_ ? -1 : (w >= zone_hi_ ? 1 : 0);
    if (zone != run_end_) {
      close_run(p.rise);
      if (zone != 0) {
        run_end_ = zone;
        run_start_ = p.rise;
        run_line_ = p.line;
        run_state_ = state_;
      }
    }
    run_last_fall_ = p.fall;
  }
  have_rise_ = true;
  last_rise_ = p.rise;
  last_line_ = p.line;
  last_state_ = state_;
}

void Checker::end(Tick end) {
  if (pulses_ < spec_.min_pulses)
    log_.add({Rule::signal, start_, end - start_, static_cast<Femtos>(spec_.min_pulses), '#', 0, -1, -1, pulses_});
  const Tick from = have_rise_ ? last_rise_ : start_;
  if (spec_.has_gap && end - from > gap_)
    log_.add({Rule::frame_gap, from, end - from, spec_.max_gap, '>', have_rise_ ? last_line_ : 0, last_state_});
  if (enabled(Rule::end_dwell)) close_run(run_last_fall_);
}

}  // namespace servoscope
