#include "servoscope/avr/timer_pin.hpp"

namespace servoscope {

std::uint32_t TimerPin::top() const {
  switch (mode_.top) {
    case TopFrom::fixed: return mode_.fixed_top;
    case TopFrom::icr: return regs_.icr;
    case TopFrom::ocra: return mode_.pwm() ? latched_[0] : regs_.ocr[0];
  }
  return regs_.max();
}

std::uint32_t TimerPin::compare() const { return mode_.pwm() ? latched_[out_.unit] : regs_.ocr[out_.unit]; }

void TimerPin::set_pin(std::uint64_t cycle, int level) {
  if (level == pin_) return;
  if (!budget_.spend(cycle)) {
    running_ = false;
    return;
  }
  pin_ = level;
  edge_(cycle, level);
}

void TimerPin::on_match(std::uint64_t at) {
  if (!regs_.drives(out_.unit)) return;
  const int com = regs_.com(out_.unit);
  if (com == 1) return set_pin(at, pin_ == 1 ? 0 : 1);
  int level = com == 2 ? 0 : 1;  // clear (10) or set (11) on the match
  if (mode_.phase_correct() && down_) level ^= 1;  // counting down: the other way
  set_pin(at, level);
}

void TimerPin::sync(std::uint64_t cycle) {
  if (!running_) return;
  const std::uint64_t n = static_cast<std::uint64_t>(regs_.prescaler());
  const std::uint64_t ticks = (cycle - base_) / n;
  if (ticks == 0) return;
  // only called when no event lies before `cycle`, so the count moves freely
  tcnt_ = down_ ? tcnt_ - static_cast<std::uint32_t>(ticks) : tcnt_ + static_cast<std::uint32_t>(ticks);
  base_ += ticks * n;
}

void TimerPin::run_until(std::uint64_t until) {
  bottom_.valid = false;  // registers may have changed since the last call
  while (running_) {
    const std::uint32_t t = top(), o = compare();
    // At BOTTOM with the pin, the compare value, TOP and the direction as
    // they were one BOTTOM ago, and no pin change in between, every later
    // period is the same and changes nothing (TOP = 0, or OCRnx beyond TOP):
    // skip to the last whole period before `until` instead of stepping
    // through billions of them.
    if (tcnt_ == 0) {
      if (bottom_.valid && bottom_.changes == budget_.changes() && bottom_.pin == pin_ && bottom_.ocr == o &&
          bottom_.top == t && bottom_.down == down_ && base_ > bottom_.cycle) {
        const std::uint64_t period = base_ - bottom_.cycle;
        if (until > base_) base_ += (until - base_) / period * period;
      }
      bottom_ = {base_, budget_.changes(), pin_, o, t, down_, true};
    }
    const std::uint64_t n = static_cast<std::uint64_t>(regs_.prescaler());
    std::uint32_t k;  // ticks to the next event
    if (mode_.wave == Waveform::fast) {
      // the match takes effect as TCNT passes OCRnx; at OCRnx = TOP only a
      // toggle sees it (with the wrap), a clear or a set leaves the pin as BOTTOM put it
      const std::uint32_t match = o + 1;
      k = (tcnt_ < match && match <= t) ? match - tcnt_ : t + 1 - tcnt_;
    } else if (mode_.phase_correct()) {
      if (!down_) k = (tcnt_ < o) ? o - tcnt_ : (t > tcnt_ ? t - tcnt_ : 1);
      else k = (tcnt_ > o) ? tcnt_ - o : (tcnt_ > 0 ? tcnt_ : 1);
    } else {  // normal, CTC (and the reserved modes, counted as normal)
      const std::uint32_t wrap = tcnt_ <= t ? t + 1 : regs_.max() + 1;  // past TOP: run to MAX
      k = (tcnt_ < o && o < wrap) ? o - tcnt_ : wrap - tcnt_;
    }
    if (k == 0) k = 1;
    const std::uint64_t at = base_ + std::uint64_t{k} * n;
    if (at > until) return;
    base_ = at;
    if (mode_.wave == Waveform::fast) {
      const int com = regs_.com(out_.unit);
      tcnt_ += k;
      if (tcnt_ == o + 1 && tcnt_ <= t) on_match(at);
      if (tcnt_ > t) {  // BOTTOM
        if (o == t && com == 1) on_match(at);  // the toggle at OCRnA = TOP
        tcnt_ = 0;
        latch();
        if (regs_.drives(out_.unit) && com >= 2) set_pin(at, com == 2 ? 1 : 0);
      }
    } else if (mode_.phase_correct()) {
      tcnt_ = down_ ? tcnt_ - k : tcnt_ + k;
      if (tcnt_ == o) on_match(at);
      const bool pfc = mode_.wave == Waveform::phase_freq;
      if (!down_ && tcnt_ >= t) {
        down_ = true;
        if (!pfc) latch();
      } else if (down_ && tcnt_ == 0) {
        down_ = false;
        if (pfc) latch();
      }
    } else {
      tcnt_ += k;
      if (tcnt_ == o) on_match(at);
      if (tcnt_ == t + 1 || tcnt_ == regs_.max() + 1) tcnt_ = 0;
    }
  }
}

void TimerPin::write(std::uint64_t cycle, TimerReg r, std::uint8_t v) {
  if (budget_.exhausted()) return;
  run_until(cycle);
  sync(cycle);
  const bool was = running_;
  const bool commits = r == TimerReg::ocr_a_l || r == TimerReg::ocr_b_l || r == TimerReg::icr_l;
  regs_.write(r, v);
  if (r == TimerReg::ctrl_a || r == TimerReg::ctrl_b) {
    mode_ = regs_.mode();
    running_ = regs_.prescaler() != 0;
    if (running_ && !was) {
      base_ = cycle;  // the counter resumes, the prescaler with it
      // starting at BOTTOM: fast PWM sets (COM = 10) or clears the output at
      // BOTTOM, so it takes that level at once (as simavr draws it); phase
      // correct modes change it only on compare matches (datasheet table 16-3),
      // so the pin keeps its level until the first one
      if (mode_.pwm() && tcnt_ == 0 && regs_.drives(out_.unit) && regs_.com(out_.unit) >= 2) {
        latch();
        if (mode_.wave == Waveform::fast) set_pin(cycle, regs_.com(out_.unit) == 2 ? 1 : 0);
      }
    }
  }
  if (commits && !mode_.pwm()) latch();  // unbuffered
  if (!running_ && !was && mode_.pwm()) latch();  // before the start
}

void TimerPin::write16(std::uint64_t cycle, TimerReg low, std::uint16_t v) {
  const TimerReg high = low == TimerReg::icr_l ? TimerReg::icr_h : low == TimerReg::ocr_b_l ? TimerReg::ocr_b_h : TimerReg::ocr_a_h;
  write(cycle, high, static_cast<std::uint8_t>(v >> 8));
  write(cycle, low, static_cast<std::uint8_t>(v & 0xff));
}

}  // namespace servoscope
