#include "servoscope/read/analog_edges.hpp"

#include <algorithm>
#include <cmath>

namespace servoscope {

Tick AnalogEdges::cross(Tick t0, double v0, Tick t1, double v1, double ref) {
  if (v1 == v0) return t1;
  const double f = std::clamp((ref - v0) / (v1 - v0), 0.0, 1.0);
  return t0 + static_cast<Tick>(std::llround(f * static_cast<double>(t1 - t0)));
}

void AnalogEdges::decide_levels() {
  ready_ = true;
  if (opt_.levels) {
    low_ = opt_.levels->first;
    high_ = opt_.levels->second;
  } else if (!buffer_.empty()) {
    // the finite samples only (invalid ones are NaN); no index below is
    // computed from a value that was not checked
    float lo = INFINITY, hi = -INFINITY;
    for (auto& b : buffer_)
      if (std::isfinite(b.v)) lo = std::min(lo, b.v), hi = std::max(hi, b.v);
    if (!(hi > lo) || !std::isfinite(hi - lo)) {
      flat_ = true;
      return;
    }
    // histogram, then the mode of each half, refined to the mean of its bin
    constexpr int kBins = 1000;
    std::vector<std::uint32_t> count(kBins, 0);
    std::vector<double> sum(kBins, 0);
    const double scale = (kBins - 1) / (static_cast<double>(hi) - lo);
    for (auto& b : buffer_) {
      if (!std::isfinite(b.v)) continue;
      const int k = std::clamp(static_cast<int>((b.v - lo) * scale), 0, kBins - 1);
      ++count[static_cast<std::size_t>(k)];
      sum[static_cast<std::size_t>(k)] += b.v;
    }
    auto mode = [&](int from, int to) {
      int best = from;
      for (int k = from; k < to; ++k)
        if (count[static_cast<std::size_t>(k)] > count[static_cast<std::size_t>(best)]) best = k;
      return sum[static_cast<std::size_t>(best)] / std::max<std::uint32_t>(1, count[static_cast<std::size_t>(best)]);
    };
    low_ = mode(0, kBins / 2);
    high_ = mode(kBins / 2, kBins);
  }
  const double amp = high_ - low_;
  if (!(amp > 0)) {
    flat_ = true;
    return;
  }
  mid_ = low_ + opt_.mid * amp;
  upper_ = mid_ + opt_.hysteresis * amp / 2;
  lower_ = mid_ - opt_.hysteresis * amp / 2;
  r10_ = low_ + 0.1 * amp;
  r90_ = low_ + 0.9 * amp;
  quiet_hi_ = std::max({r90_, upper_, mid_});
  quiet_lo_ = std::min({r10_, lower_, mid_});
  if (tap_.tap) tap_.tap->levels(low_, high_, lower_, mid_, upper_);
  out_.levels(AnalogLevels{low_, high_, lower_, mid_, upper_, opt_.levels.has_value()});
  for (auto& b : buffer_) process(b.t, b.v, b.line);
  buffer_.clear();
  buffer_.shrink_to_fit();
}

void AnalogEdges::sample_any(Tick t, double v, std::uint32_t line) {
  if (ready_) {
    if (!flat_) process(t, v, line);
    return;
  }
  if (opt_.levels) {
    decide_levels();
    if (!flat_) process(t, v, line);
    return;
  }
  buffer_.push_back({t, static_cast<float>(v), line});
  if (buffer_.size() >= kLevelSamples) decide_levels();
}

void AnalogEdges::finish() {
  if (!ready_) decide_levels();
  if (have_metrics_) {
    out_.metrics(pending_metrics_);
    have_metrics_ = false;
  }
  if (held_) out_.edge(held_t_, held_level_, held_line_);
  held_ = false;
}

void AnalogEdges::deliver(Tick t, int level, std::uint32_t line) {
  if (min_width_ <= 0) return out_.edge(t, level, line);
  if (held_ && t - held_t_ < min_width_) {  // a glitch: drop both edges
    held_ = false;
    return;
  }
  if (held_) out_.edge(held_t_, held_level_, held_line_);
  held_ = true;
  held_t_ = t;
  held_level_ = level;
  held_line_ = line;
}

void AnalogEdges::invalid(Tick t, std::uint32_t line) {
  // the level is unknown from here: what was held is delivered, the edge in
  // progress and its metrics are dropped, and the next valid sample starts
  // afresh (its level known, not an edge)
  if (held_) out_.edge(held_t_, held_level_, held_line_);
  held_ = false;
  if (state_ >= 0) out_.edge(t, -1, line);
  state_ = -1;
  have_prev_ = have_metrics_ = false;
  have_up_mid_ = have_down_mid_ = have_up10_ = have_down90_ = want90_ = want10_ = false;
  quiet_ok_ = false;
}

void AnalogEdges::process(Tick t, double v, std::uint32_t line) {
  if (!std::isfinite(v)) return invalid(t, line);
  if (tap_.tap && t >= tap_.from && t <= tap_.to) tap_.tap->sample(t, v);
  if (have_prev_) {
    // reference crossings between the previous sample and this one
    if (prev_v_ < mid_ && v >= mid_) up_mid_ = cross(prev_t_, prev_v_, t, v, mid_), have_up_mid_ = true;
    if (prev_v_ > mid_ && v <= mid_) down_mid_ = cross(prev_t_, prev_v_, t, v, mid_), have_down_mid_ = true;
    if (prev_v_ < r10_ && v >= r10_) up10_ = cross(prev_t_, prev_v_, t, v, r10_), have_up10_ = true;
    if (prev_v_ > r90_ && v <= r90_) down90_ = cross(prev_t_, prev_v_, t, v, r90_), have_down90_ = true;
    if (want90_ && prev_v_ < r90_ && v >= r90_) {
      pending_metrics_.transition = have_up10_ ? cross(prev_t_, prev_v_, t, v, r90_) - up10_ : -1;
      want90_ = false;
    }
    if (want10_ && prev_v_ > r10_ && v <= r10_) {
      pending_metrics_.transition = have_down90_ ? cross(prev_t_, prev_v_, t, v, r10_) - down90_ : -1;
      want10_ = false;
    }
  }
  if (state_ == 1) peak_ = std::max(peak_, v);
  if (state_ == 0) peak_ = std::min(peak_, v);

  int next = state_;
  if (v >= upper_) next = 1;
  else if (v <= lower_) next = 0;
  if (next != state_) {
    const bool first = state_ < 0;
    if (!first && have_metrics_) {
      // the previous edge's overshoot ran until now
      const double amp = high_ - low_;
      pending_metrics_.overshoot = pending_metrics_.rising ? std::max(0.0, (peak_ - high_) / amp)
                                                           : std::max(0.0, (low_ - peak_) / amp);
      out_.metrics(pending_metrics_);
      have_metrics_ = false;
    }
    state_ = next;
    if (first) {
      deliver(t, next, line);  // the level at the start is known, not an edge in time
    } else {
      edge_t_ = next == 1 ? (have_up_mid_ ? up_mid_ : t) : (have_down_mid_ ? down_mid_ : t);
      if (tap_.tap && edge_t_ >= tap_.from && edge_t_ <= tap_.to) tap_.tap->crossing(edge_t_, next);
      deliver(edge_t_, next, line);
      pending_metrics_ = EdgeMetrics{next == 1, -1, 0};
      have_metrics_ = true;
      want90_ = next == 1 && v < r90_;
      want10_ = next == 0 && v > r10_;
      if (next == 1 && v >= r90_) pending_metrics_.transition = have_up10_ ? cross(prev_t_, prev_v_, t, v, r90_) - up10_ : -1;
      if (next == 0 && v <= r10_) pending_metrics_.transition = have_down90_ ? cross(prev_t_, prev_v_, t, v, r10_) - down90_ : -1;
    }
    peak_ = v;
  }
  have_prev_ = true;
  quiet_ok_ = !tap_.tap;
  prev_t_ = t;
  prev_v_ = v;
}

}  // namespace servoscope
