#include "servoscope/generate/pulse_train.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace servoscope {
namespace {
constexpr Femtos kMaxSchedule = 9'000'000'000'000'000'000;  // 9000 s
}  // namespace

PulseTrain plan_pulses(const Schedule& schedule, const Spec& spec, Femtos period) {
  PulseTrain t;
  t.period = period > 0 ? period : spec.has_period ? spec.period_nominal : femtos_from_seconds(20e-3);
  for (const auto& s : schedule)
    if (__builtin_add_overflow(t.end, s.duration, &t.end) || t.end > kMaxSchedule)
      throw InputError(s.at, fmt::format("the schedule runs past {} s here: servoscope times a waveform exactly up to "
                                         "that",
                                         kMaxSchedule / 1'000'000'000'000'000));

  // Segment boundaries, and the width each segment commands.
  std::vector<Femtos> starts;
  std::vector<Femtos> widths;
  Femtos at = 0;
  for (const auto& s : schedule) {
    starts.push_back(at);
    const Femtos w = commanded_width(s, spec);
    if (s.kind != Segment::Kind::off && w >= t.period)
      throw InputError(s.at, fmt::format("a pulse of {} does not fit a frame of {}", format_duration(seconds_from_femtos(w), 1e-9),
                                         format_duration(seconds_from_femtos(t.period), 1e-9)));
    widths.push_back(w);
    const int state = s.kind == Segment::Kind::state ? s.state : 0;
    if (t.states.empty() || t.states.back().state != state) t.states.push_back({at, state});
    at += s.duration;
  }

  std::size_t seg = 0;
  for (Femtos frame = kLeadIn; frame < t.end; frame += t.period) {
    while (seg + 1 < starts.size() && starts[seg + 1] <= frame) ++seg;
    const Segment& s = schedule[seg];
    if (s.kind == Segment::Kind::off) continue;
    if (frame + widths[seg] > t.end) break;
    t.pulses.push_back({frame, frame + widths[seg], s.kind == Segment::Kind::state ? s.state : 0});
  }
  return t;
}

void add_jitter(PulseTrain& train, Femtos sigma, std::mt19937_64& rng) {
  if (sigma <= 0) return;
  std::normal_distribution<double> n(0.0, static_cast<double>(sigma));
  constexpr Femtos kMin = 1'000'000;  // 1 ns
  Femtos last_fall = 0;
  for (auto& p : train.pulses) {
    p.rise = std::max(last_fall + kMin, p.rise + static_cast<Femtos>(std::llround(n(rng))));
    p.fall = std::max(p.rise + kMin, p.fall + static_cast<Femtos>(std::llround(n(rng))));
    last_fall = p.fall;
  }
}

void quantise(PulseTrain& train, Femtos grid) {
  if (grid <= 1) return;
  auto q = [grid](Femtos t) { return (t + grid / 2) / grid * grid; };
  for (auto& p : train.pulses) {
    p.rise = q(p.rise);
    p.fall = std::max(q(p.fall), p.rise + grid);
  }
  for (auto& s : train.states) s.time = q(s.time);
  train.end = q(train.end);
}

}  // namespace servoscope
