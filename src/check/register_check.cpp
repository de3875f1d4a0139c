#include "servoscope/check/register_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace servoscope {

RegisterCheck::RegisterCheck(Timescale ts, double clock_hz, CompareOutput pin, ViolationLog& log, bool icr_traced,
                             bool ocra_traced)
    : ts_(ts),
      log_(log),
      match_(ts, [this](const PulseMatch::Rebuilt& e) { missing(e); }),
      chip_(ts, clock_hz, pin, [this](Tick t, int level) { match_.edge(t, level); }),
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
  if (regs_.prescaler() != 0) running_prescaler_ = regs_.prescaler();
  // the clock started: where a simulator that sets the pin only at a wrap leaves the first frame empty
  if (r == regs_.clock_register() && !running && regs_.prescaler() != 0) starts_.push_back(t);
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

void RegisterCheck::missing(const PulseMatch::Rebuilt& e) {
  // in a frame of the work-around's restart, simavr's artefact, not the firmware's
  while (!restarts_.empty() && restarts_.front() < e.rise) restarts_.pop_front();
  if (!restarts_.empty() && restarts_.front() <= e.fall) {
    ++artefacts_;
    return;
  }
  // a pulse at the clock's start that the pin lacks: the first frame left empty
  const Tick tol = ts_.ceil_ticks(static_cast<Femtos>(std::max(running_prescaler_, 1) * chip_.fs_per_cycle()) + ts_.fs_per_tick);
  while (!starts_.empty() && starts_.front() < e.rise - tol) starts_.pop_front();
  if (!starts_.empty() && starts_.front() <= e.rise + tol) ++first_frame_missing_;
  else ++other_missing_;
  match_.log_missing(e, log_);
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
  // (the clock that timed the pulse: the firmware may have stopped it since)
  const int n = std::max(running_prescaler_, 1);
  const Femtos tolerance = static_cast<Femtos>(n * chip_.fs_per_cycle()) + ts_.fs_per_tick;
  const Tick tol = ts_.ceil_ticks(tolerance);
  // the capture has been read up to the next rise: the registers are known that far
  chip_.run_until(p.period >= 0 ? p.rise + p.period : p.fall + tol);
  const PulseMatch::Match m = match_.match(p, tol);
  while (!restarts_.empty() && restarts_.front() < p.rise - tol) restarts_.pop_front();
  const bool restarted = !restarts_.empty() && restarts_.front() <= p.fall;
  if (!m.mismatch) return;
  if (restarted) {
    ++artefacts_;
    return;
  }
  match_.count_mismatch(p, m, static_cast<Femtos>(n * chip_.fs_per_cycle()), static_cast<Femtos>(chip_.fs_per_cycle()));
  log_.add({Rule::register_mismatch, p.rise, p.width(), m.expected, '~', p.line, state});
}

std::string RegisterCheck::diagnosis() const {
  // avr8js: pulses one tick short, and (it sets the pin only at BOTTOM) no pulse in the frame the clock starts
  const bool first_frame_only = other_missing_ == 0 && first_frame_missing_ > 0;
  const std::string first_frame =
      first_frame_only ? fmt::format("; and the pin lacks the pulse the chip draws as the clock starts ({} start{}): it "
                                     "is set only at the first BOTTOM, one frame in",
                                     first_frame_missing_, first_frame_missing_ == 1 ? "" : "s")
                       : "";
  if (match_.all_one_count_short() && (first_frame_only || match_.missing() == 0))
    return "every pulse that differs is one timer tick shorter than the registers give (give or take a CPU cycle): "
           "the pin is high for OCR" + pin().name().substr(2) + " ticks where the datasheet says OCR" + pin().name().substr(2) +
           " + 1, its edges on instruction boundaries" + first_frame + " — as avr8js 0.21.1 draws fast PWM (docs/avr8js.md), not the chip";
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

void RegisterCheck::finish(Tick end) {
  if (!regs_.drives(pin().unit) && judged_ == 0) return;  // never connected: nothing to say of this pin
  if (top_untraced()) return;
  chip_.run_until(end);
  const Tick until = chip_.exhausted() ? chip_.exhausted_at() : end;
  match_.finish(until);
}

}  // namespace servoscope
