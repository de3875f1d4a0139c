#include "analog_model.hpp"

#include <numbers>

namespace servoscope {

namespace {
// 10 % to 90 % of a raised cosine takes this fraction of the whole ramp.
const double kRaisedCosine1090 = (std::acos(-0.8) - std::acos(0.8)) / std::numbers::pi;
}

AnalogModel::AnalogModel(const PulseTrain& train, const WaveOptions& o, double sample_s)
    : low_(o.low + o.offset), amp_(o.high - o.low) {
  for (const auto& p : train.pulses) {
    edges_.push_back({p.rise, +1});
    edges_.push_back({p.fall, -1});
  }
  double rise = o.rise_time;
  if (o.overshoot > 0 && rise <= 0) rise = 2 * sample_s;  // ringing needs an edge to ring after
  ramp_ = rise > 0 ? rise / kRaisedCosine1090 : 0;
  if (o.overshoot > 0) {
    const double f = o.ring_hz > 0 ? o.ring_hz : 0.5 / ramp_;
    ring_w_ = 2 * std::numbers::pi * f;
    decay_ = 1.5 / f;  // falls to 1/e in one and a half cycles
    os_ = o.overshoot;
    ring_gain_ = os_ / std::exp(-0.25 / f / decay_);  // so the first peak, a quarter cycle in, is `overshoot`
  }
  before_ = static_cast<Femtos>(ramp_ / 2 * 1e15) + 1;
  after_ = before_ + (os_ > 0 ? static_cast<Femtos>(12 * decay_ * 1e15) : 0);
}

double AnalogModel::step(double x) const {
  if (ramp_ <= 0) return x >= 0 ? 1.0 : 0.0;
  const double h = ramp_ / 2;
  if (x <= -h) return 0.0;
  if (x < h) return 0.5 - 0.5 * std::cos(std::numbers::pi * (x + h) / ramp_);
  if (os_ <= 0) return 1.0;
  const double y = x - h;
  return 1.0 + ring_gain_ * std::exp(-y / decay_) * std::sin(ring_w_ * y);
}

double AnalogModel::at(Femtos t) {
  while (settled_ < edges_.size() && edges_[settled_].first + after_ < t) level_ += edges_[settled_++].second;
  double v = level_;
  for (std::size_t i = settled_; i < edges_.size() && edges_[i].first - before_ <= t; ++i)
    v += edges_[i].second * step(static_cast<double>(t - edges_[i].first) / 1e15);
  return low_ + amp_ * v;
}

}  // namespace servoscope
