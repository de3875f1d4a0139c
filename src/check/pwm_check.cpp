#include "servoscope/check/pwm_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace servoscope {

PwmCheck::PwmCheck(Timescale ts, double clock_hz, PwmChannel ch, ViolationLog& log)
    : ts_(ts),
      log_(log),
      match_(ts, [this](const PulseMatch::Rebuilt& e) { missing(e); }),
      chip_(ts, clock_hz, ch, [this](Tick t, int level) { match_.edge(t, level); }) {}

void PwmCheck::write(Tick t, PwmReg r, std::uint32_t v) {
  const PwmPin& pin = chip_.pin();
  const bool was = pin.running(), was_phase = was && pin.regs().phase_correct();
  chip_.write(t, r, v);
  if (!was && pin.running()) {
    ever_ran_ = true;
    if (!pin.regs().phase_correct()) starts_.push_back(t);
  }
  const bool phase = pin.running() && pin.regs().phase_correct();
  if (phase) phase_ran_ = true;
  if (phase && !was_phase) wraps_at_phase_ = pin.wraps();
  if (!phase && was_phase) phase_wraps_ += pin.wraps() - wraps_at_phase_;
  if (phase && r == PwmReg::intr && ((v >> channel().slice) & 1u)) ++phase_intr_clears_;
}

// One count of the slice (rounded up to whole cycles) and the capture's tick.
Tick PwmCheck::tolerance() const {
  const Femtos count = static_cast<Femtos>(std::ceil(chip_.pin().cycles_per_count() * chip_.fs_per_cycle()));
  return ts_.ceil_ticks(count + ts_.fs_per_tick);
}

void PwmCheck::missing(const PulseMatch::Rebuilt& e) {
  // which artefact, if any, leaves this pulse out (the rule fails either
  // way: the pin does not follow the registers)
  const Tick tol = tolerance();
  while (!starts_.empty() && starts_.front() < e.rise - tol) starts_.pop_front();
  if (!starts_.empty() && starts_.front() <= e.rise + tol) ++first_period_missing_;
  else if (phase_ran_) ++phase_missing_;
  else ++other_missing_;
  match_.log_missing(e, log_);
}

void PwmCheck::on_pulse(const Pulse& p, int state) {
  if (chip_.exhausted() || chip_.pin().gated()) return;
  if (!ever_ran_) {
    ++not_running_;  // the slice never ran: the GPIO is some other function's
    return;
  }
  ++judged_;
  const Tick tol = tolerance();
  // the capture has been read up to the next rise: the registers are known that far
  chip_.run_until(p.period >= 0 ? p.rise + p.period : p.fall + tol);
  const PulseMatch::Match m = match_.match(p, tol);
  if (!m.mismatch) return;
  ++pin_mismatches_;
  match_.count_mismatch(p, m, static_cast<Femtos>(chip_.pin().cycles_per_count() * chip_.fs_per_cycle()),
                        static_cast<Femtos>(chip_.fs_per_cycle()));
  log_.add({Rule::register_mismatch, p.rise, p.width(), m.expected, '~', p.line, state});
}

void PwmCheck::finish(Tick end) {
  if (!ever_ran_ || chip_.pin().gated()) return;
  chip_.run_until(end);
  if (chip_.pin().running() && chip_.pin().regs().phase_correct()) phase_wraps_ += chip_.pin().wraps() - wraps_at_phase_;
  match_.finish(chip_.exhausted() ? chip_.exhausted_at() : end);
}

std::string PwmCheck::diagnosis() const {
  const std::string ch = channel().name();
  const std::uint64_t lacks = first_period_missing_ + phase_missing_ + other_missing_;
  if (pin_mismatches_ == 0 && lacks > 0 && lacks == first_period_missing_)
    return fmt::format("the pin lacks only the first pulse after the slice starts ({} start{}): it stays low for the "
                       "first period and rises at the counter's first wrap, where the chip raises it at the start "
                       "(the counter is 0, below CC) — as rp2040js 1.4.1 draws trailing-edge PWM, raising the pin "
                       "only at a wrap (docs/rp2040js.md), not the chip",
                       first_period_missing_, first_period_missing_ == 1 ? "" : "s");
  // the firmware paced by the wrap interrupt, cleared twice as often as the chip would raise it
  const std::string intr =
      phase_intr_clears_ >= 4 && static_cast<double>(phase_intr_clears_) > 1.5 * static_cast<double>(phase_wraps_)
          ? fmt::format("; and the firmware cleared the slice's wrap interrupt {} times where the chip wraps {} "
                        "times: rp2040js raises it at TOP and at 0, the chip once a period, at 0, so firmware paced by "
                        "it ran twice as fast as it would on the chip, and the timing the rules judge is the "
                        "emulator's",
                        phase_intr_clears_, phase_wraps_)
          : "";
  if (pin_mismatches_ == 0 && lacks > 0 && phase_missing_ > 0 && other_missing_ == 0)
    return fmt::format("the slice of {} runs in phase-correct mode (CSR.PH_CORRECT) and the pin shows none of its "
                       "{} pulses: rp2040js 1.4.1 never raises the pin in that mode (docs/rp2040js.md), the chip "
                       "does{}",
                       ch, phase_missing_, intr);
  return fmt::format("the pin does not follow the PWM slice {} registers the same capture traces ({} pulse{} unlike "
                     "the rebuilt ones, {} rebuilt pulse{} it lacks) — or the signal is not {} (--signal, "
                     "--register-pin tell which it is)",
                     channel().slice, pin_mismatches_, pin_mismatches_ == 1 ? "" : "s", lacks, lacks == 1 ? "" : "s", ch);
}

}  // namespace servoscope
