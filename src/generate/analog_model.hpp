// The voltage a scope's front end would see for a pulse train: each edge a
// raised-cosine ramp centred on its 50 % crossing (so the ideal crossing is
// the planned edge time), then a damped ringing that starts at the top of the
// ramp and peaks at `overshoot`. Edges far enough behind are settled and add
// their full step, so each sample costs only the edges still moving.
#pragma once
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "servoscope/generate/waveform.hpp"

namespace servoscope {

class AnalogModel {
 public:
  AnalogModel(const PulseTrain& train, const WaveOptions& o, double sample_s);
  // The ideal voltage at schedule time `t`; calls come in increasing t.
  double at(Femtos t);

 private:
  double step(double x) const;  // response to a unit step at x = 0 (seconds)
  std::vector<std::pair<Femtos, int>> edges_;  // time, +1 rising / -1 falling
  std::size_t settled_ = 0;                    // edges_[0, settled_) no longer move
  int level_ = 0;                              // their sum
  double low_, amp_;
  double ramp_ = 0;                            // ramp duration (s)
  double os_ = 0, ring_w_ = 0, decay_ = 0, ring_gain_ = 0;
  Femtos before_ = 0, after_ = 0;              // how far an edge reaches before / after its time
};

}  // namespace servoscope
