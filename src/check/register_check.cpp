#include "servoscope/check/register_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace servoscope {

RegisterCheck::RegisterCheck(Timescale ts, double clock_hz, ViolationLog& log)
    : ts_(ts),
      fs_per_cycle_(1e15 / clock_hz),
      log_(log),
      pin_([this](std::uint64_t cycle, int level) {
        const Tick t = tick_of(cycle);
        if (level == 1) {
          rise_ = t;
          high_ = true;
        } else if (high_) {
          expected_.push_back({rise_, t});
          high_ = false;
        }
      }) {
  pin_.reset(0);
}

std::uint64_t RegisterCheck::cycle_of(Tick t) const {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(t) * static_cast<double>(ts_.fs_per_tick) / fs_per_cycle_));
}

Tick RegisterCheck::tick_of(std::uint64_t cycle) const {
  return std::llround(static_cast<double>(cycle) * fs_per_cycle_ / static_cast<double>(ts_.fs_per_tick));
}

void RegisterCheck::write(Tick t, T1Reg r, std::uint8_t v) {
  const bool running = regs_.prescaler() != 0;
  regs_.write(r, v);
  // the work-around stops the clock and starts it again at once; a clock
  // stopped for longer (or for good) is the firmware's doing, judged as such
  if (r == T1Reg::tccr1b && running && regs_.prescaler() == 0) stopped_at_ = t;
  if (r == T1Reg::tccr1b && !running && regs_.prescaler() != 0 && stopped_at_ >= 0) {
    if (cycle_of(t) - cycle_of(stopped_at_) <= kRestartCycles) {
      restarts_.push_back(stopped_at_);
      ++restarts_total_;
    }
    stopped_at_ = -1;
  }
  // what simavr 1.6 is known to draw wrongly (docs/simavr.md)
  const bool now_running = regs_.prescaler() != 0;
  if (now_running) {
    const int m = regs_.wgm();
    if (!started_ && (r == T1Reg::tccr1b || r == T1Reg::tccr1a)) started_ = true;
    if ((m >= 1 && m <= 3) || (m >= 8 && m <= 11)) phase_correct_mode_ = m;
    if (running && m == 14 && r == T1Reg::icr1l) icr_late_ = true;
    if (running && m == 14 && r == T1Reg::ocr1al) ++ocr_while_running_;
  }
  if (r == T1Reg::tccr1a) tccr1a_written_ = true;
  pin_.write(cycle_of(t), r, v);
}

void RegisterCheck::missing(const Expected& e) {
  if (e.seen) return;
  // in a frame of the work-around's restart, simavr's artefact, not the firmware's
  while (!restarts_.empty() && restarts_.front() < e.rise) restarts_.pop_front();
  if (!restarts_.empty() && restarts_.front() <= e.fall) {
    ++artefacts_;
    return;
  }
  Femtos w = 0;
  if (__builtin_mul_overflow(e.fall - e.rise, ts_.fs_per_tick, &w)) w = INT64_MAX / 2;
  log_.add({Rule::register_mismatch, e.rise, 0, w, '!', 0, -1});
}

void RegisterCheck::on_pulse(const Pulse& p, int state) {
  if (pin_.exhausted()) return;
  if (regs_.com1a() == 0) {
    ++disconnected_;  // OC1A disconnected: the registers say nothing of this pin
    return;
  }
  ++judged_;
  const int n = std::max(regs_.prescaler(), 1);
  const Femtos tolerance = static_cast<Femtos>(n * fs_per_cycle_) + ts_.fs_per_tick;
  const Tick tol = ts_.ceil_ticks(tolerance);
  // the capture has been read up to the next rise: the registers are known that far
  pin_.run_until(cycle_of(p.period >= 0 ? p.rise + p.period : p.fall + tol));
  // the rebuilt pulse nearest to this one (the two drift apart by the
  // simulator's artefacts, never by a frame); those passed over never
  // reached the pin
  const Tick near = ts_.ceil_ticks(femtos_from_seconds(1e-3));
  while (expected_.size() >= 2 && std::llabs(expected_[1].rise - p.rise) <= std::llabs(expected_[0].rise - p.rise)) {
    if (expected_[0].rise < p.rise - near) missing(expected_[0]);
    expected_.pop_front();
  }
  while (!restarts_.empty() && restarts_.front() < p.rise - tol) restarts_.pop_front();
  const bool restarted = !restarts_.empty() && restarts_.front() <= p.fall;
  Femtos expected_width = 0;
  bool mismatch = true;
  if (!expected_.empty() && std::llabs(expected_.front().rise - p.rise) <= near) {
    const Tick w = expected_.front().fall - expected_.front().rise;
    if (__builtin_mul_overflow(w, ts_.fs_per_tick, &expected_width)) expected_width = INT64_MAX / 2;
    mismatch = std::llabs(p.width() - w) > tol;
    expected_.front().seen = true;
    if (w > 0) {
      const double k = static_cast<double>(p.width()) / static_cast<double>(w);
      ratio_min_ = ratios_ ? std::min(ratio_min_, k) : k;
      ratio_max_ = ratios_ ? std::max(ratio_max_, k) : k;
      ++ratios_;
    }
  }
  if (!mismatch) return;
  if (restarted) ++artefacts_;
  else log_.add({Rule::register_mismatch, p.rise, p.width(), expected_width, '~', p.line, state});
}

std::string RegisterCheck::diagnosis() const {
  if (phase_correct_mode_ >= 0)
    return "Timer1 runs in phase-correct mode " + std::to_string(phase_correct_mode_) +
           ", which simavr 1.6 does not draw on OC1A, whatever the order of the writes; simulate in fast PWM "
           "(mode 14) to see the pin, or rely on the chip's pin";
  if (icr_late_)
    return "ICR1 (TOP) was written after the Timer1 clock started in mode 14, and simavr 1.6 then never toggles "
           "OC1A; work-around: write ICR1 and OCR1A before setting TCCR1B's clock-select bits";
  if (ocr_while_running_ > restarts_total_)
    return "OCR1A was written while Timer1 ran in mode 14, and simavr 1.6 never re-reads it there (fixed in simavr "
           "1.8): the pin keeps the first width; work-around: stop and restart the clock after each write "
           "(TCCR1B &= ~CS; TCCR1B |= CS)";
  return "simavr's pin does not follow the Timer1 registers the same capture traces";
}

double RegisterCheck::width_ratio() const {
  if (ratios_ < 3 || ratio_min_ <= 0 || ratio_max_ / ratio_min_ > 1.001) return 0;
  const double k = (ratio_min_ + ratio_max_) / 2;
  return std::fabs(k - 1) > 0.01 ? k : 0;
}

void RegisterCheck::finish(Tick end) {
  if (regs_.com1a() == 0 && judged_ == 0) return;  // never connected: nothing to say of this pin
  pin_.run_until(cycle_of(end));
  const Tick until = pin_.exhausted() ? tick_of(pin_.exhausted_at()) : end;
  for (const Expected& e : expected_)
    if (e.fall <= until) missing(e);
  expected_.clear();
}

}  // namespace servoscope
