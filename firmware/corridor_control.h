/* The corridor controller's logic, shared by the AVR firmware (corridor.c)
 * and its host build (corridor_host.c), which differ only in their HAL:
 *   hal_write_ocr1a(ticks)   the compare value for a pulse of `ticks` ticks
 *   hal_write_portd(state)   the state number on PORTD
 *   hal_stop_timer()         the run is over: stop the signal
 *   hal_read_cm(cm)          with -DCORRIDOR_LIVE: the six distances now, in
 *                            cm (the closed loop, scripts/corridor, feeds
 *                            them to the ADC); without it, the scripted
 *                            corridor of corridor_scenario.h
 * On the AVR these write the registers; on the host they log the writes as
 * a timer trace (docs/timer-trace.md). */
#ifndef CORRIDOR_CONTROL_H
#define CORRIDOR_CONTROL_H
#include <stdint.h>

#include "corridor_decide.h"
#include "corridor_scenario.h"

typedef struct {
  uint8_t segment, frames_left, done;
  uint16_t frames, pending_ticks, current_ticks;
} corridor_ctl;

static void hal_write_ocr1a(uint16_t ticks);
static void hal_write_portd(uint8_t state);
static void hal_stop_timer(void);
#ifdef CORRIDOR_LIVE
static void hal_read_cm(uint8_t cm[6]);
#endif

static inline uint16_t corridor_ticks_of(uint8_t state) {
  uint16_t t = spec_state_ticks[state];
#ifdef FAULT_STATE_TABLE
  if (state == 5) t = 4400;
#endif
#ifdef FAULT_END_DWELL
  if (state >= 7 && state <= 10) t = 2000;
#endif
#ifdef TABLE_SHIFT_STATE
  /* A timing change, not a fault: one table entry moved by TABLE_SHIFT_TICKS
   * timer ticks of 0.5 us, for `servoscope diff`'s test (simavr_diff.sh). */
  if (state == TABLE_SHIFT_STATE) t = (uint16_t)(t + TABLE_SHIFT_TICKS);
#endif
  return t;
}

static inline void corridor_init(corridor_ctl* c) {
  c->segment = 0;
  c->frames_left = corridor_scenario[0].frames;
  c->done = 0;
  c->frames = 0;
  c->current_ticks = c->pending_ticks = spec_state_ticks[0];
}

/* One Timer1 overflow (TOP): the width decided last frame goes to OCR1A
 * first, then the sensors are read, the Para-analyzer decides, and the new
 * state goes to PORTD; its width follows at the next overflow. */
static inline void corridor_on_top(corridor_ctl* c) {
  if (c->pending_ticks != c->current_ticks) {
    c->current_ticks = c->pending_ticks;
    hal_write_ocr1a(c->current_ticks);
  }
#ifdef CORRIDOR_LIVE
  /* the world answers: no script, no end */
  uint8_t cm[6];
  hal_read_cm(cm);
  const uint8_t live = corridor_decide(cm);
  hal_write_portd(live);
  c->pending_ticks = corridor_ticks_of(live);
  ++c->frames;
  return;
#endif
  if (c->segment >= CORRIDOR_SEGMENTS) {
    hal_stop_timer();
    c->done = 1;
    return;
  }
  const uint8_t state = corridor_decide(corridor_scenario[c->segment].cm);
  hal_write_portd(state);
  c->pending_ticks = corridor_ticks_of(state);
  ++c->frames;
  if (--c->frames_left == 0) {
    ++c->segment;
    if (c->segment < CORRIDOR_SEGMENTS) c->frames_left = corridor_scenario[c->segment].frames;
  }
}

#endif
