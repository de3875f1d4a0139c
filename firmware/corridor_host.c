/* Host build of the corridor controller: the same logic (corridor_control.h)
 * with a timer HAL that logs every register write as a timer trace
 * (docs/timer-trace.md) instead of touching hardware. Time is counted in CPU
 * cycles as on the ATmega328P at 16 MHz: the init writes at cycle 0, each
 * Timer1 overflow every SPEC_FRAME_TICKS × 8 cycles, its writes a fixed
 * interrupt latency after it. servoscope rebuilds OC1A from the trace with
 * the real chip's semantics. */
#include <stdio.h>

#include "corridor_control.h"

#define CYCLES_PER_TICK 8 /* prescaler 8 */
#define ISR_LATENCY 90    /* cycles from TOP to the first write in the handler */

static unsigned long long now;

static void hal_write_ocr1a(uint16_t ticks) { printf("%llu,OCR1A,%u\n", now, (unsigned)(ticks - 1)); }
static void hal_write_portd(uint8_t state) { printf("%llu,PORTD,%u\n", now + 40, state); }
static void hal_stop_timer(void) { printf("%llu,TCCR1B,0x00\n", now); }

int main(void) {
  corridor_ctl ctl;
  corridor_init(&ctl);
  printf("# servoscope timer-trace 1\n# timer atmega328p timer1\n# clock_hz 16000000\n# signals PORTD\n");
  printf("cycle,register,value\n");
  printf("0,PORTD,0\n0,ICR1,%u\n0,OCR1A,%u\n", SPEC_FRAME_TICKS - 1u, (unsigned)(ctl.current_ticks - 1));
  printf("0,TCCR1A,0x82\n0,TCCR1B,0x1a\n"); /* COM1A1 | WGM11; WGM13 | WGM12 | CS11: mode 14 */
  for (unsigned long long frame = 1; !ctl.done; ++frame) {
    now = frame * SPEC_FRAME_TICKS * CYCLES_PER_TICK + ISR_LATENCY;
    corridor_on_top(&ctl);
  }
  return 0;
}
