#include "servoscope/avr/timer1_pin.hpp"

#include <algorithm>

namespace servoscope {

std::uint32_t Timer1Pin::top() const {
  switch (regs_.wgm()) {
    case 5: case 1: return 0xff;
    case 6: case 2: return 0x1ff;
    case 7: case 3: return 0x3ff;
    case 8: case 10: case 12: case 14: return regs_.icr1;
    case 9: case 11: case 15: case 4: return fast_pwm() || phase_correct() ? ocr_latched_ : regs_.ocr1a;
    default: return 0xffff;
  }
}

bool Timer1Pin::fast_pwm() const {
  const int m = regs_.wgm();
  return m == 5 || m == 6 || m == 7 || m == 14 || m == 15;
}

bool Timer1Pin::phase_correct() const {
  const int m = regs_.wgm();
  return (m >= 1 && m <= 3) || (m >= 8 && m <= 11);
}

void Timer1Pin::set_pin(std::uint64_t cycle, int level) {
  if (level == pin_) return;
  if (changes_ >= kMaxChanges) {
    exhausted_ = true;
    exhausted_at_ = cycle;
    running_ = false;
    return;
  }
  pin_ = level;
  ++changes_;
  out_(cycle, level);
}

void Timer1Pin::sync(std::uint64_t cycle) {
  if (!running_) return;
  const std::uint64_t n = static_cast<std::uint64_t>(regs_.prescaler());
  const std::uint64_t ticks = (cycle - base_) / n;
  if (ticks == 0) return;
  // only called when no event lies before `cycle`, so the count moves freely
  tcnt_ = down_ ? tcnt_ - static_cast<std::uint32_t>(ticks) : tcnt_ + static_cast<std::uint32_t>(ticks);
  base_ += ticks * n;
}

void Timer1Pin::run_until(std::uint64_t until) {
  bottom_.valid = false;  // registers may have changed since the last call
  while (running_) {
    // At BOTTOM with the pin, the latched compare value and the direction as
    // they were one BOTTOM ago, and no pin change in between, every later
    // period is the same and changes nothing (TOP = 0, or OCR1A beyond TOP):
    // skip to the last whole period before `until` instead of stepping
    // through billions of them.
    if (tcnt_ == 0) {
      if (bottom_.valid && bottom_.changes == changes_ && bottom_.pin == pin_ && bottom_.ocr == ocr_latched_ &&
          bottom_.down == down_ && base_ > bottom_.cycle) {
        const std::uint64_t period = base_ - bottom_.cycle;
        if (until > base_) base_ += (until - base_) / period * period;
      }
      bottom_ = {base_, changes_, pin_, ocr_latched_, down_, true};
    }
    const std::uint64_t n = static_cast<std::uint64_t>(regs_.prescaler());
    const int com = regs_.com1a();
    const std::uint32_t t = top();
    std::uint32_t k;  // ticks to the next event
    if (fast_pwm()) {
      const std::uint32_t match = std::uint32_t{ocr_latched_} + 1;
      k = (tcnt_ < match && match <= t) ? match - tcnt_ : t + 1 - tcnt_;
    } else if (phase_correct()) {
      const std::uint32_t o = ocr_latched_;
      if (!down_) k = (tcnt_ < o) ? o - tcnt_ : (t > tcnt_ ? t - tcnt_ : 1);
      else k = (tcnt_ > o) ? tcnt_ - o : (tcnt_ > 0 ? tcnt_ : 1);
    } else {  // normal / CTC
      const std::uint32_t o = regs_.ocr1a;
      const std::uint32_t wrap = tcnt_ <= t ? t + 1 : 0x10000;  // past TOP: run to 0xFFFF
      k = (tcnt_ < o && o < wrap) ? o - tcnt_ : wrap - tcnt_;
    }
    if (k == 0) k = 1;
    const std::uint64_t at = base_ + std::uint64_t{k} * n;
    if (at > until) return;
    base_ = at;
    if (fast_pwm()) {
      tcnt_ += k;
      if (tcnt_ == std::uint32_t{ocr_latched_} + 1 && tcnt_ <= t) {
        if (com == 2) set_pin(at, 0);
        if (com == 3) set_pin(at, 1);
      }
      if (tcnt_ > t) {  // BOTTOM
        tcnt_ = 0;
        ocr_latched_ = regs_.ocr1a;
        if (com == 2) set_pin(at, 1);
        if (com == 3) set_pin(at, 0);
      }
    } else if (phase_correct()) {
      tcnt_ = down_ ? tcnt_ - k : tcnt_ + k;
      const bool pfc = regs_.wgm() == 8 || regs_.wgm() == 9;
      if (tcnt_ == ocr_latched_ && com >= 2) set_pin(at, (down_ ? 1 : 0) ^ (com == 3 ? 1 : 0));
      if (!down_ && tcnt_ >= t) {
        down_ = true;
        if (!pfc) ocr_latched_ = regs_.ocr1a;
      } else if (down_ && tcnt_ == 0) {
        down_ = false;
        if (pfc) ocr_latched_ = regs_.ocr1a;
      }
    } else {
      tcnt_ += k;
      if (tcnt_ == regs_.ocr1a && com == 1) set_pin(at, pin_ == 1 ? 0 : 1);
      if (tcnt_ == t + 1 || tcnt_ == 0x10000) tcnt_ = 0;
    }
  }
}

void Timer1Pin::write(std::uint64_t cycle, T1Reg r, std::uint8_t v) {
  if (exhausted_) return;
  run_until(cycle);
  sync(cycle);
  const bool was = running_;
  const bool commits = r == T1Reg::ocr1al || r == T1Reg::icr1l;
  regs_.write(r, v);
  if (r == T1Reg::tccr1b || r == T1Reg::tccr1a) {
    running_ = regs_.prescaler() != 0;
    if (running_ && !was) {
      base_ = cycle;  // the counter resumes, the prescaler with it
      // starting at BOTTOM: fast PWM sets (COM1A = 2) or clears the output at
      // BOTTOM, so it takes that level at once (as simavr draws it); phase
      // correct modes change it only on compare matches (datasheet table 16-3),
      // so the pin keeps its level until the first one
      if ((fast_pwm() || phase_correct()) && tcnt_ == 0 && regs_.com1a() >= 2) {
        ocr_latched_ = regs_.ocr1a;
        if (fast_pwm()) set_pin(cycle, regs_.com1a() == 2 ? 1 : 0);
      }
    }
  }
  if (commits && !(fast_pwm() || phase_correct())) ocr_latched_ = regs_.ocr1a;  // unbuffered
  if (!running_ && !was && (fast_pwm() || phase_correct())) ocr_latched_ = regs_.ocr1a;  // before the start
}

void Timer1Pin::write16(std::uint64_t cycle, bool icr, std::uint16_t v) {
  write(cycle, icr ? T1Reg::icr1h : T1Reg::ocr1ah, static_cast<std::uint8_t>(v >> 8));
  write(cycle, icr ? T1Reg::icr1l : T1Reg::ocr1al, static_cast<std::uint8_t>(v & 0xff));
}

}  // namespace servoscope
