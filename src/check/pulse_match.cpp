#include "servoscope/check/pulse_match.hpp"

#include "servoscope/check/checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace servoscope {

void PulseMatch::edge(Tick t, int level) {
  if (level == 1) {
    rise_ = t;
    high_ = true;
  } else if (high_) {
    rebuilt_.push_back({rise_, t, last_rise_ >= 0 ? rise_ - last_rise_ : -1});
    last_rise_ = rise_;
    high_ = false;
  }
}

PulseMatch::Match PulseMatch::match(const Pulse& p, Tick tol) {
  // the rebuilt pulse nearest to this one (the two drift apart by the
  // simulator's artefacts, never by a frame); those passed over never
  // reached the pin
  const Tick near = ts_.ceil_ticks(femtos_from_seconds(1e-3));
  while (rebuilt_.size() >= 2 && std::llabs(rebuilt_[1].rise - p.rise) <= std::llabs(rebuilt_[0].rise - p.rise)) {
    if (rebuilt_[0].rise < p.rise - near && !rebuilt_[0].seen) {
      ++missing_count_;
      missing_(rebuilt_[0]);
    }
    rebuilt_.pop_front();
  }
  Match m;
  if (!rebuilt_.empty() && std::llabs(rebuilt_.front().rise - p.rise) <= near) {
    Rebuilt& e = rebuilt_.front();
    const Tick w = e.fall - e.rise;
    if (__builtin_mul_overflow(w, ts_.fs_per_tick, &m.expected)) m.expected = INT64_MAX / 2;
    m.mismatch = std::llabs(p.width() - w) > tol;
    e.seen = true;
    if (w > 0) {
      const double k = static_cast<double>(p.width()) / static_cast<double>(w);
      ratio_min_ = ratios_ ? std::min(ratio_min_, k) : k;
      ratio_max_ = ratios_ ? std::max(ratio_max_, k) : k;
      ++ratios_;
    }
    if (e.since > 0 && pin_rise_ >= 0) {
      const double k = static_cast<double>(p.rise - pin_rise_) / static_cast<double>(e.since);
      frame_min_ = frame_ratios_ ? std::min(frame_min_, k) : k;
      frame_max_ = frame_ratios_ ? std::max(frame_max_, k) : k;
      ++frame_ratios_;
    }
  }
  pin_rise_ = p.rise;
  return m;
}

void PulseMatch::count_mismatch(const Pulse& p, const Match& m, Femtos count_fs, Femtos cycle_fs) {
  // a pin one count short, give or take a CPU cycle: high for OCR1A ticks
  // where the datasheet says OCR1A + 1, its edges on instruction boundaries
  // (avr8js); a mismatch with no rebuilt pulse beside it is not
  ++mismatched_;
  const Femtos d = p.width() * ts_.fs_per_tick - m.expected;
  if (m.expected > 0 && d <= -(count_fs - cycle_fs) && d >= -(count_fs + cycle_fs + ts_.fs_per_tick)) ++one_count_short_;
}

void PulseMatch::finish(Tick until) {
  for (const Rebuilt& e : rebuilt_)
    if (e.fall <= until && !e.seen) {
      ++missing_count_;
      missing_(e);
    }
  rebuilt_.clear();
}

double PulseMatch::width_ratio() const {
  if (ratios_ < 3 || ratio_min_ <= 0 || ratio_max_ / ratio_min_ > 1.001) return 0;
  const double k = (ratio_min_ + ratio_max_) / 2;
  if (std::fabs(k - 1) <= 0.01) return 0;
  // widths alone off by k, frames not: another pin, not another clock
  if (frame_ratios_ < 2 || frame_min_ <= 0 || std::fabs(frame_min_ / k - 1) > 0.01 || std::fabs(frame_max_ / k - 1) > 0.01)
    return 0;
  return k;
}

void PulseMatch::log_missing(const Rebuilt& e, ViolationLog& log) const {
  Femtos w = 0;
  if (__builtin_mul_overflow(e.fall - e.rise, ts_.fs_per_tick, &w)) w = INT64_MAX / 2;
  log.add({Rule::register_mismatch, e.rise, 0, w, '!', 0, -1});
}

}  // namespace servoscope
