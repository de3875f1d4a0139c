/* The controller's decision, shared by the AVR firmware and the host build:
 * six distances → evidence μ, λ → Para-analyzer state (spec's control values
 * and ranges, from the generated corridor_states.h). */
#ifndef CORRIDOR_DECIDE_H
#define CORRIDOR_DECIDE_H
#include "corridor_states.h"
#include "servoscope/para/para_analyzer.h"

static inline int32_t corridor_side(const uint8_t* cm) {
#if SPEC_COMBINE_MEAN
  return ((int32_t)cm[0] + cm[1] + cm[2]) / 3;
#else
  uint8_t m = cm[0];
  if (cm[1] < m) m = cm[1];
  if (cm[2] < m) m = cm[2];
  return m;
#endif
}

static inline uint8_t corridor_decide(const uint8_t cm[6]) {
  static const pa_control control = SPEC_CONTROL;
  const int16_t free_left = pa_normalise(corridor_side(cm), SPEC_MIN_RANGE, SPEC_MAX_RANGE);
  const int16_t free_right = pa_normalise(corridor_side(cm + 3), SPEC_MIN_RANGE, SPEC_MAX_RANGE);
  const int16_t mu = free_right, lambda = (int16_t)(PA_PER_UNIT - free_left);
#if SPEC_CHAIN_SEED
  return pa_state_seed(mu, lambda, &control);
#else
  return pa_state(mu, lambda, &control);
#endif
}

#endif
