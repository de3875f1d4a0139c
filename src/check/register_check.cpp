#include "servoscope/check/register_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace servoscope {

RegisterCheck::RegisterCheck(Timescale ts, double clock_hz, CompareOutput pin, ViolationLog& log, bool icr_traced,
                             bool ocra_traced)
    : ts_(ts),
      log_(log),
      chip_(ts, clock_hz, pin,
            [this](Tick t, int level) {
              if (level == 1) {
                rise_ = t;
                high_ = true;
              } else if (high_) {
                expected_.push_back({rise_, t, last_rise_ >= 0 ? rise_ - last_rise_ : -1});
                last_rise_ = rise_;
                high_ = false;
              }
            }),
      regs_(pin.timer, pin.layout),
      icr_traced_(icr_traced),
      ocra_traced_(ocra_traced) {}

bool RegisterCheck::top_untraced() const {
  const TopFrom top = regs_.mode().top;
  return (top == TopFrom::icr && !icr_traced_) || (top == TopFrom::ocra && !ocra_traced_ && pin().unit != 0);
}

std::string RegisterCheck::top_register() const {
  const CompareOutput p = pin();
  return regs_.mode().top == TopFrom::icr ? register_name(p.timer, p.layout, TimerReg::icr_l)
                                           : register_name(p.timer, p.layout, TimerReg::ocr_a_l);
}

void RegisterCheck::write(Tick t, TimerReg r, std::uint8_t v) {
  const bool running = regs_.prescaler() != 0;
  regs_.write(r, v);
  // the work-around stops the clock and starts it again at once; a clock
  // stopped for longer (or for good) is the firmware's doing, judged as such
  if (r == regs_.clock_register() && running && regs_.prescaler() == 0) stopped_at_ = t;
  if (r == regs_.clock_register() && !running && regs_.prescaler() != 0 && stopped_at_ >= 0) {
    if (chip_.cycle_of(t) - chip_.cycle_of(stopped_at_) <= kRestartCycles) {
      restarts_.push_back(stopped_at_);
      ++restarts_total_;
    }
    stopped_at_ = -1;
  }
  // what simavr 1.6 is known to draw wrongly on OC1A (docs/simavr.md)
  if (regs_.prescaler() != 0 && pin() == kOC1A) {
    const int m = regs_.wgm();
    if (regs_.mode().phase_correct()) phase_correct_mode_ = m;
    if (running && m == 14 && r == TimerReg::icr_l) icr_late_ = true;
    if (running && m == 14 && r == TimerReg::ocr_a_l) ++ocr_while_running_;
  }
  if (r == TimerReg::ctrl_a) control_written_ = true;
  const Connection now{t, regs_.drives(pin().unit), top_untraced()};
  if (now.drives != connection_.back().drives || now.top_untraced != connection_.back().top_untraced)
    connection_.push_back(now);
  chip_.write(t, r, v);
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
  if (chip_.exhausted()) return;
  while (connection_.size() >= 2 && connection_[1].from <= p.rise) connection_.pop_front();
  if (!connection_.front().drives) {
    ++disconnected_;  // the output disconnected: the registers say nothing of this pin
    return;
  }
  if (connection_.front().top_untraced) {
    ++untraced_top_;
    return;
  }
  ++judged_;
  const int n = std::max(regs_.prescaler(), 1);
  const Femtos tolerance = static_cast<Femtos>(n * chip_.fs_per_cycle()) + ts_.fs_per_tick;
  const Tick tol = ts_.ceil_ticks(tolerance);
  // the capture has been read up to the next rise: the registers are known that far
  chip_.run_until(p.period >= 0 ? p.rise + p.period : p.fall + tol);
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
    if (const Tick since = expected_.front().since; since > 0 && pin_rise_ >= 0) {
      const double k = static_cast<double>(p.rise - pin_rise_) / static_cast<double>(since);
      frame_min_ = frame_ratios_ ? std::min(frame_min_, k) : k;
      frame_max_ = frame_ratios_ ? std::max(frame_max_, k) : k;
      ++frame_ratios_;
    }
  }
  pin_rise_ = p.rise;
  if (!mismatch) return;
  if (!restarted) {
    // a pin one timer tick short, give or take a CPU cycle: high for OCR1A
    // ticks where the datasheet says OCR1A + 1, its edges on instruction
    // boundaries (avr8js); a mismatch with no rebuilt pulse beside it is not
    ++mismatched_;
    const Femtos d = p.width() * ts_.fs_per_tick - expected_width, tick = n * chip_.fs_per_cycle();
    if (expected_width > 0 && d <= -(tick - chip_.fs_per_cycle()) && d >= -(tick + chip_.fs_per_cycle() + ts_.fs_per_tick))
      ++one_tick_short_;
  }
  if (restarted) ++artefacts_;
  else log_.add({Rule::register_mismatch, p.rise, p.width(), expected_width, '~', p.line, state});
}

std::string RegisterCheck::diagnosis() const {
  if (mismatched_ > 0 && one_tick_short_ == mismatched_)
    return "every pulse that differs is one timer tick shorter than the registers give (give or take a CPU cycle): "
           "the pin is high for OCR" + pin().name().substr(2) + " ticks where the datasheet says OCR" + pin().name().substr(2) +
           " + 1, its edges on instruction boundaries — as avr8js 0.21.1 draws fast PWM (docs/avr8js.md), not the chip";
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
  return "simavr's pin does not follow the Timer" + std::to_string(pin().timer) +
         " registers the same capture traces — or the signal is not " + pin().name() +
         " (--signal, --register-pin, --elf tell which pin it is)";
}

double RegisterCheck::width_ratio() const {
  if (ratios_ < 3 || ratio_min_ <= 0 || ratio_max_ / ratio_min_ > 1.001) return 0;
  const double k = (ratio_min_ + ratio_max_) / 2;
  if (std::fabs(k - 1) <= 0.01) return 0;
  // widths alone off by k, frames not: another pin, not another clock
  if (frame_ratios_ < 2 || frame_min_ <= 0 || std::fabs(frame_min_ / k - 1) > 0.01 || std::fabs(frame_max_ / k - 1) > 0.01)
    return 0;
  return k;
}

void RegisterCheck::finish(Tick end) {
  if (!regs_.drives(pin().unit) && judged_ == 0) return;  // never connected: nothing to say of this pin
  if (top_untraced()) return;
  chip_.run_until(end);
  const Tick until = chip_.exhausted() ? chip_.exhausted_at() : end;
  for (const Expected& e : expected_)
    if (e.fall <= until) missing(e);
  expected_.clear();
}

}  // namespace servoscope
