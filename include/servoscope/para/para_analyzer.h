/*
 * The Para-analyzer of Paraconsistent Annotated Evidential Logic Eτ, in exact
 * integer arithmetic: C99, no allocation, no floating point, so that the
 * checker on the host and the firmware on an 8-bit AVR compute the same state
 * for the same evidence. Both include this header.
 *
 * Evidence is in per-mille: mu (favourable) and lambda (unfavourable) are
 * 0..1000 for 0..1. The certainty degree Gc = mu - lambda and the
 * contradiction degree Gct = mu + lambda - 1000 lie in -1000..1000, as do
 * the four control values:
 *   c1 upper certainty (the seed's vcve), c2 lower certainty (vcfa),
 *   c3 upper contradiction (vcic),        c4 lower contradiction (vcpa).
 *
 * States use the seed paper's numbering, 1..12 (see pa_state_name), and 0
 * for "no decision". Rule for boundaries and ties: the canonical chain tests
 * the twelve conditions in order and the first that holds wins, so certainty
 * beats contradiction where extreme regions meet ((1, 0.5) is state 1), and
 * on the axes Gc = 0 or Gct = 0 the lower-numbered quadrant state wins. With
 * c2 < 0 < c1 and c4 < 0 < c3 every point of the unit square gets a state.
 */
#ifndef SERVOSCOPE_PARA_ANALYZER_H
#define SERVOSCOPE_PARA_ANALYZER_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int16_t c1, c2, c3, c4; /* per-mille, -1000..1000 */
} pa_control;

#define PA_CONTROL_DEFAULT {500, -500, 500, -500}
#define PA_PER_UNIT 1000
#define PA_NO_STATE 0

static inline int16_t pa_abs16(int16_t v) { return (int16_t)(v < 0 ? -v : v); }
static inline int16_t pa_certainty(int16_t mu, int16_t lambda) { return (int16_t)(mu - lambda); }
static inline int16_t pa_contradiction(int16_t mu, int16_t lambda) { return (int16_t)(mu + lambda - PA_PER_UNIT); }

/* The canonical chain (the reference table; the seed's chain with its three
 * errata fixed), then the fail-safe PA_NO_STATE. */
static inline uint8_t pa_state(int16_t mu, int16_t lambda, const pa_control* c) {
  const int16_t gc = pa_certainty(mu, lambda), gct = pa_contradiction(mu, lambda);
  const int16_t agc = pa_abs16(gc), agct = pa_abs16(gct);
  if (gc >= c->c1) return 1;
  if (gc <= c->c2) return 2;
  if (gct >= c->c3) return 3;
  if (gct <= c->c4) return 4;
  if (gc >= 0 && gc < c->c1) {
    if (gct >= 0 && gct < c->c3) return gc >= gct ? 5 : 6;
    if (gct > c->c4 && gct <= 0) return gc >= agct ? 7 : 8;
  }
  if (gc > c->c2 && gc <= 0) {
    if (gct > c->c4 && gct <= 0) return agc >= agct ? 9 : 10;
    if (gct >= 0 && gct < c->c3) return agc >= gct ? 11 : 12;
  }
  return PA_NO_STATE;
}

/* The seed paper's chain exactly as printed (section 4.3), errata included:
 * its conditions for states 10, 11 and 12 never hold and it has no final
 * else, so many points get PA_NO_STATE. Kept to demonstrate the errata. */
static inline uint8_t pa_state_seed(int16_t mu, int16_t lambda, const pa_control* c) {
  const int16_t gce = pa_certainty(mu, lambda), gin = pa_contradiction(mu, lambda);
  const int16_t mgin = pa_abs16(gin), mgce = pa_abs16(gce);
  if (gce >= c->c1) return 1;
  if (gce <= c->c2) return 2;
  if (gin >= c->c3) return 3;
  if (gin <= c->c4) return 4;
  if (gce >= 0 && gce < c->c1 && gin >= 0 && gin < c->c3 && gce >= gin) return 5;
  if (gce >= 0 && gce < c->c1 && gin >= 0 && gin < c->c3 && gce < gin) return 6;
  if (gce >= 0 && gce < c->c1 && gin > c->c4 && gin <= 0 && gce >= mgin) return 7;
  if (gce >= 0 && gce < c->c1 && gin > c->c4 && gin <= 0 && gce < mgin) return 8;
  if (gce > c->c2 && gce <= 0 && gin > c->c4 && gin <= 0 && mgce >= mgin) return 9;
  if (gce > c->c2 && gce <= 0 && gin > c->c4 && gce < gin && gin <= 0) return 10;
  if (gce > c->c2 && gce <= 0 && gin >= 0 && gin < c->c3 && gce >= gin) return 11;
  if (gce <= 0 && gce < c->c2 && gin >= 0 && gin < c->c3 && gce < gin) return 12;
  return PA_NO_STATE;
}

/* Normalised free distance in per-mille: 0 at or below min, 1000 at or above
 * max, floor(1000 (d - min) / (max - min)) between. Distances in any one
 * integer unit (mm, or cm × 1000 on the host). */
static inline int16_t pa_normalise(int32_t d, int32_t min, int32_t max) {
  if (d <= min) return 0;
  if (d >= max) return PA_PER_UNIT;
  return (int16_t)(((int64_t)(d - min) * PA_PER_UNIT) / (max - min));
}

#ifdef __cplusplus
}
#endif

#endif /* SERVOSCOPE_PARA_ANALYZER_H */
