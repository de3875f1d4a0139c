// The ideal servo signal a schedule commands under a spec: one pulse at the
// start of every frame, its width from the segment in force when the frame
// starts; `off` frames have none. This is the truth the waveform writers draw
// (with their impairments) and the round-trip tests compare against.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_GENERATE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <random>
#include <vector>

#include "servoscope/generate/schedule.hpp"
#include "servoscope/check/spec.hpp"

namespace servoscope {

struct PlannedPulse {
  Femtos rise = 0, fall = 0;  // 50 % crossings
  int state = 0;              // the [[state]] it commands, 0 if none
  Femtos width() const { return fall - rise; }
};

struct StateChange {
  Femtos time = 0;
  int state = 0;  // 0: no state (an angle, width or off segment)
};

struct PulseTrain {
  Femtos period = 0;   // frame period
  Femtos end = 0;      // the schedule's end
  std::vector<PlannedPulse> pulses;
  std::vector<StateChange> states;  // where the commanded state changes, from time 0
};

// The first frame starts this far in, so every capture opens low as a scope
// trace of an idle line does.
inline constexpr Femtos kLeadIn = 1'000'000'000'000;  // 1 ms

// Frames of spec.period_nominal (20 ms without [period]), or `period` if > 0.
// A pulse that would not end before the schedule does is left out. Throws
// InputError at a segment whose width is not shorter than the period.
PulseTrain plan_pulses(const Schedule& schedule, const Spec& spec, Femtos period = 0);

// Timing jitter: each edge moved by a Gaussian of `sigma`, keeping every
// pulse at least 1 ns long and edges in order.
void add_jitter(PulseTrain& train, Femtos sigma, std::mt19937_64& rng);

// Edges to the nearest multiple of `grid` (a digital clock).
void quantise(PulseTrain& train, Femtos grid);

}  // namespace servoscope
