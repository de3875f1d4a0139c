#include "servoscope/horn/horn_model.hpp"

#include <algorithm>
#include <cmath>

namespace servoscope {

Femtos ServoSpec::width_of(double deg) const {
  return pulse_a + static_cast<Femtos>(std::llround((deg - angle_a) / deg_per_fs()));
}

double ServoSpec::deadband_deg() const {
  return deadband_angle ? *deadband_angle : std::fabs(static_cast<double>(deadband) * deg_per_fs());
}

HornModel::HornModel(const ServoSpec& servo, Timescale ts, HornSink& sink)
    : servo_(servo),
      sink_(sink),
      rate_(servo.speed_deg_s * ts.tick_seconds()),
      deadband_(servo.deadband_deg()),
      dead_ticks_(ts.floor_ticks(servo.dead_time)),
      accept_lo_(ts.ceil_ticks(servo.accept_min)),
      accept_hi_(ts.floor_ticks(servo.accept_max)),
      fs_per_tick_(ts.fs_per_tick) {}

void HornModel::emit(Tick to, double b) {
  if (to <= t_) return;
  HornSegment s{t_, to, theta_, b, command_, false};
  // pressing: resting on a stop with the command past it by more than the
  // deadband, so the servo keeps driving into it
  if (theta_ == b && ((b == servo_.stop_max && command_ - b > deadband_) || (b == servo_.stop_min && b - command_ > deadband_)))
    s.pressing = true;
  sink_.on_segment(s);
  t_ = to;
  theta_ = b;
}

void HornModel::advance(Tick t) {
  while (t_ < t) {
    if (theta_ == target_) {
      emit(t, theta_);
      return;
    }
    const double dist = std::fabs(target_ - theta_);
    const double need = dist / rate_;  // ticks to get there at the no-load speed
    if (need <= static_cast<double>(t - t_)) {
      const Tick arrive = std::min(t, t_ + std::max<Tick>(1, std::llround(need)));
      emit(arrive, target_);
    } else {
      emit(t, theta_ + std::copysign(rate_ * static_cast<double>(t - t_), target_ - theta_));
    }
  }
}

void HornModel::apply(Tick t, double command) {
  ++commands_;
  if (!started_) {
    // the horn before the first command is unknown: where the spec says, or
    // already at that command (the model starts from there)
    started_ = true;
    first_ = t_ = t;
    theta_ = servo_.clamp(servo_.start_deg.value_or(command));
    target_ = theta_;
  } else {
    advance(t);
  }
  command_ = command;
  const double goal = servo_.clamp(command);
  // inside the deadband the servo does not drive: the horn stays (and a
  // moving horn stops) where it is
  target_ = std::fabs(goal - theta_) > deadband_ ? goal : theta_;
  sink_.on_command(t, command);
}

void HornModel::on_pulse(const Pulse& p) {
  if (p.width() < accept_lo_ || p.width() > accept_hi_) {
    ++ignored_;
    return;
  }
  command(p.fall, servo_.angle_of(p.width() * fs_per_tick_));
}

void HornModel::command(Tick at, double deg) {
  const Tick due = at + dead_ticks_;
  if (pending_.size() < kMaxPending) pending_.emplace_back(due, deg);
  else pending_.back().second = deg;
  // no later command comes before this one: every command due by now applies
  while (!pending_.empty() && pending_.front().first <= at) {
    apply(pending_.front().first, pending_.front().second);
    pending_.pop_front();
  }
}

void HornModel::run_to(Tick t) {
  while (!pending_.empty() && pending_.front().first <= t) {
    apply(pending_.front().first, pending_.front().second);
    pending_.pop_front();
  }
  if (started_) advance(t);
}

void HornModel::finish(Tick end) {
  run_to(end);
  pending_.clear();  // due after the capture's end: never seen to act
}

}  // namespace servoscope
