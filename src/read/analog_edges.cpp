#include "servoscope/read/analog_edges.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace servoscope {

Tick AnalogEdges::cross(Tick t0, double v0, Tick t1, double v1, double ref) {
  if (v1 == v0) return t1;
  const double f = std::clamp((ref - v0) / (v1 - v0), 0.0, 1.0);
  return t0 + static_cast<Tick>(std::llround(f * static_cast<double>(t1 - t0)));
}

namespace {

// Otsu's separability of a histogram given as (count, sum) per bin: the best
// between-class variance over the total (the spread within a bin ignored).
double otsu(const std::vector<std::uint64_t>& n, const std::vector<double>& sum) {
  double N = 0, S = 0;
  for (std::size_t k = 0; k < n.size(); ++k) N += static_cast<double>(n[k]), S += sum[k];
  if (N < 2) return 1;
  const double mean = S / N;
  double total = 0;
  for (std::size_t k = 0; k < n.size(); ++k)
    if (n[k]) total += static_cast<double>(n[k]) * (sum[k] / static_cast<double>(n[k]) - mean) * (sum[k] / static_cast<double>(n[k]) - mean);
  if (!(total > 0)) return 1;
  double w0 = 0, s0 = 0, best = 0;
  for (std::size_t k = 0; k + 1 < n.size(); ++k) {
    w0 += static_cast<double>(n[k]);
    s0 += sum[k];
    if (w0 == 0 || w0 == N) continue;
    const double m0 = s0 / w0, m1 = (S - s0) / (N - w0);
    best = std::max(best, w0 * (N - w0) / N * (m0 - m1) * (m0 - m1));
  }
  return best / total;
}

}  // namespace

// The first window's amplitude histogram: 1000 bins over its finite range
// (count and sum a bin); empty when the window holds one value or none.
struct WindowHistogram {
  static constexpr int kBins = 1000;
  float lo = INFINITY, hi = -INFINITY;
  std::vector<std::uint64_t> count;
  std::vector<double> sum;
  std::uint64_t total = 0;
  template <class Buffer>
  explicit WindowHistogram(const Buffer& buffer) {
    for (auto& b : buffer)
      if (std::isfinite(b.v)) lo = std::min(lo, b.v), hi = std::max(hi, b.v);
    if (!(hi > lo) || !std::isfinite(hi - lo)) return;
    count.assign(kBins, 0);
    sum.assign(kBins, 0);
    const double scale = (kBins - 1) / (static_cast<double>(hi) - lo);
    for (auto& b : buffer) {
      if (!std::isfinite(b.v)) continue;
      const int k = std::clamp(static_cast<int>((b.v - lo) * scale), 0, kBins - 1);
      ++count[static_cast<std::size_t>(k)];
      sum[static_cast<std::size_t>(k)] += b.v;
      ++total;
    }
  }
  bool empty() const { return count.empty(); }
};

void AnalogEdges::decide_levels(const WindowHistogram* window) {
  ready_ = true;
  std::uint64_t surveyed = 0;
  if (opt_.levels) {
    low_ = opt_.levels->first;
    high_ = opt_.levels->second;
  } else if (!buffer_.empty()) {
    // the finite samples only (invalid ones are NaN); no index below is
    // computed from a value that was not checked
    // histogram, then the mode of each half, refined to the mean of its bin
    std::optional<WindowHistogram> own;
    const WindowHistogram& w = window ? *window : own.emplace(buffer_);
    if (w.empty()) {
      flat_ = true;
      return;
    }
    constexpr int kBins = WindowHistogram::kBins;
    const auto& count = w.count;
    const auto& sum = w.sum;
    surveyed = w.total;
    separability_ = otsu(count, sum);
    auto mode = [&](int from, int to) {
      int best = from;
      for (int k = from; k < to; ++k)
        if (count[static_cast<std::size_t>(k)] > count[static_cast<std::size_t>(best)]) best = k;
      return sum[static_cast<std::size_t>(best)] / static_cast<double>(std::max<std::uint64_t>(1, count[static_cast<std::size_t>(best)]));
    };
    low_ = mode(0, kBins / 2);
    high_ = mode(kBins / 2, kBins);
  }
  set_references(surveyed, false);
  // the window's samples as if they came now (the quiet ones, most of
  // them, by the quiet path: what process() would do, done for less)
  for (auto& b : buffer_) sample(b.t, b.v, b.line);
  buffer_.clear();
  buffer_.shrink_to_fit();
}

void AnalogEdges::set_references(std::uint64_t surveyed, bool late) {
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
  AnalogLevels l{low_, high_, lower_, mid_, upper_, opt_.levels.has_value()};
  l.separability = opt_.levels ? 1 : separability_;
  l.bimodal = opt_.levels || separability_ >= kBimodal;
  l.surveyed = surveyed;
  l.late = late;
  out_.levels(l);
}

// ---- the survey: levels from every sample until two clear modes appear ----

void AmplitudeSurvey::start(double from, double to) {
  n.assign(kBins, 0);
  sum.assign(kBins, 0);
  lo = from;
  width = to > from ? (to - from) / (kBins - 1) : std::max(std::fabs(from) * 1e-9, 1e-12);
  vmin = from;
  vmax = from;
}

void AmplitudeSurvey::add(double v) {
  // widen (bins merge in pairs) until v fits: to the right, or to the left
  // with the old range becoming the upper half
  for (int guard = 0; guard < 2100 && !(v >= lo && v < lo + kBins * width); ++guard) {
    const bool left = v < lo;
    std::vector<std::uint64_t> n2(kBins, 0);
    std::vector<double> s2(kBins, 0);
    for (int k = 0; k < kBins; ++k) {
      const auto j = static_cast<std::size_t>(((left ? kBins : 0) + k) / 2);
      n2[j] += n[static_cast<std::size_t>(k)];
      s2[j] += sum[static_cast<std::size_t>(k)];
    }
    if (left) lo -= kBins * width;
    width *= 2;
    n.swap(n2);
    sum.swap(s2);
  }
  const int k = std::clamp(static_cast<int>(std::floor((v - lo) / width)), 0, kBins - 1);
  ++n[static_cast<std::size_t>(k)];
  sum[static_cast<std::size_t>(k)] += v;
  if (total++ == 0) vmin = vmax = v;
  vmin = std::min(vmin, v);
  vmax = std::max(vmax, v);
}

double AmplitudeSurvey::separability() const { return otsu(n, sum); }

std::pair<double, double> AmplitudeSurvey::modes() const {
  // the fullest bin of each half of [vmin, vmax], refined to its mean
  const double cut = (vmin + vmax) / 2;
  int lo_best = -1, hi_best = -1;
  for (int k = 0; k < kBins; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!n[i]) continue;
    int& best = sum[i] / static_cast<double>(n[i]) < cut ? lo_best : hi_best;
    if (best < 0 || n[i] > n[static_cast<std::size_t>(best)]) best = k;
  }
  auto mean = [&](int k, double fallback) {
    return k < 0 ? fallback : sum[static_cast<std::size_t>(k)] / static_cast<double>(n[static_cast<std::size_t>(k)]);
  };
  return {mean(lo_best, vmin), mean(hi_best, vmax)};
}

void AnalogEdges::survey(Tick t, double v, std::uint32_t line) {
  // the ring: the last kLevelSamples samples, for the replay
  buffer_[ring_next_] = {t, static_cast<float>(v), line};
  ring_next_ = (ring_next_ + 1) % buffer_.size();
  if (!std::isfinite(v)) return;
  survey_->add(v);
  if (++since_check_ < kSurveyCheck) return;
  since_check_ = 0;
  separability_ = survey_->separability();
  if (separability_ >= kBimodal) decide_from_survey(true);
}

void AnalogEdges::decide_from_survey(bool bimodal) {
  surveying_ = false;
  ready_ = true;
  if (!bimodal) separability_ = survey_->separability();
  std::tie(low_, high_) = survey_->modes();
  set_references(survey_->total, true);
  replay_ring();
  survey_.reset();
}

void AnalogEdges::replay_ring() {
  if (!flat_)
    for (std::size_t i = 0; i < buffer_.size(); ++i) {
      const Buffered& b = buffer_[(ring_next_ + i) % buffer_.size()];
      process(b.t, b.v, b.line);
    }
  buffer_.clear();
  buffer_.shrink_to_fit();
}

void AnalogEdges::sample_any(Tick t, double v, std::uint32_t line) {
  if (ready_) {
    if (!flat_) process(t, v, line);
    return;
  }
  if (surveying_) return survey(t, v, line);
  if (opt_.levels) {
    decide_levels();
    if (!flat_) process(t, v, line);
    return;
  }
  // the whole window's room at once, once the record is long enough to
  // need it: grown by doubling, it had been copied four megabytes' worth
  // and faulted in afresh at each step (a fifth of reading a 10 MB
  // record). Not at the first sample: a short record of many channels
  // would hold 2 MB a channel (a huge page).
  if (buffer_.empty()) buffer_.reserve(kWindowAtOnce);
  if (buffer_.size() == kWindowAtOnce) buffer_.reserve(kLevelSamples);
  buffer_.push_back({t, static_cast<float>(v), line});
  if (buffer_.size() >= kLevelSamples) first_window_full();
}

// The first window is full: its levels stand when it shows two clear modes;
// else the survey goes on over the whole record.
void AnalogEdges::first_window_full() {
  const WindowHistogram w(buffer_);
  if (!w.empty() && otsu(w.count, w.sum) >= kBimodal) return decide_levels(&w);
  const float lo = w.lo, hi = w.hi;
  surveying_ = true;
  survey_.emplace();
  bool any = false;
  for (auto& b : buffer_)
    if (std::isfinite(b.v)) {
      if (!any) survey_->start(std::isfinite(lo) ? lo : b.v, std::isfinite(hi) ? hi : b.v), any = true;
      survey_->add(b.v);
    }
  if (!any) survey_->start(0, 0);
  ring_next_ = 0;  // the buffer is the ring now, full, oldest first
}

void AnalogEdges::finish() {
  if (surveying_) {
    if (survey_->total == 0 || !(survey_->vmax > survey_->vmin)) {
      flat_ = true;
      surveying_ = false;
      ready_ = true;
    } else {
      separability_ = survey_->separability();
      decide_from_survey(separability_ >= kBimodal);
    }
  }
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

// The edge's 10–90 % (90–10 %) time: from the first crossing, taken from
// the sample `from`, to the second between the previous sample and (t, v).
// Both between the same two samples: not resolved, the interval its bound.
void AnalogEdges::transition(bool have_first, Tick first, Tick from, Tick t, double v, double level) {
  if (!have_first) {
    pending_metrics_.transition = -1;
  } else if (from == prev_t_) {
    pending_metrics_.transition = t - prev_t_;
    pending_metrics_.resolved = false;
  } else {
    pending_metrics_.transition = cross(prev_t_, prev_v_, t, v, level) - first;
  }
}

void AnalogEdges::process(Tick t, double v, std::uint32_t line) {
  if (!std::isfinite(v)) return invalid(t, line);
  if (tap_.tap && t >= tap_.from && t <= tap_.to) tap_.tap->sample(t, v);
  if (have_prev_) {
    // reference crossings between the previous sample and this one
    if (prev_v_ < mid_ && v >= mid_) up_mid_ = cross(prev_t_, prev_v_, t, v, mid_), have_up_mid_ = true;
    if (prev_v_ > mid_ && v <= mid_) down_mid_ = cross(prev_t_, prev_v_, t, v, mid_), have_down_mid_ = true;
    if (prev_v_ < r10_ && v >= r10_) up10_ = cross(prev_t_, prev_v_, t, v, r10_), up10_from_ = prev_t_, have_up10_ = true;
    if (prev_v_ > r90_ && v <= r90_)
      down90_ = cross(prev_t_, prev_v_, t, v, r90_), down90_from_ = prev_t_, have_down90_ = true;
    if (want90_ && prev_v_ < r90_ && v >= r90_) {
      transition(have_up10_, up10_, up10_from_, t, v, r90_);
      want90_ = false;
    }
    if (want10_ && prev_v_ > r10_ && v <= r10_) {
      transition(have_down90_, down90_, down90_from_, t, v, r10_);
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
      if (next == 1 && v >= r90_) transition(have_up10_, up10_, up10_from_, t, v, r90_);
      if (next == 0 && v <= r10_) transition(have_down90_, down90_, down90_from_, t, v, r10_);
    }
    peak_ = v;
  }
  have_prev_ = true;
  quiet_ok_ = !tap_.tap;
  prev_t_ = t;
  prev_v_ = v;
}

}  // namespace servoscope
