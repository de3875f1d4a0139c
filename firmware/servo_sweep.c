/*
 * servo_sweep: the demo capture's firmware. An ATmega328P at 16 MHz drives a
 * hobby servo on OC1A (PB1) with Timer1 in Fast PWM mode 14 (TOP = ICR1):
 * prescaler 8 gives 0.5 us ticks, ICR1 = 39999 a 20 ms frame, OCR1A = 2000..
 * 4000 a 1.0..2.0 ms pulse. It visits a few angles, holding each for a
 * number of frames, writes the step number on PORTD, then stops.
 *
 * simavr 1.6 never re-reads OCR1A in mode 14 (it treats the mode as phase
 * correct; fixed upstream in 1.8). With -DSIMAVR_TIMER1_WORKAROUND the
 * firmware stops and restarts the Timer1 clock after each OCR1A write, which
 * makes simavr recompute the compare point; on the real chip this costs one
 * frame stretched by a few CPU cycles and is harmless.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("PORTD"), .what = (void*)&PORTD},
    {AVR_MCU_VCD_SYMBOL("OCR1AL"), .what = (void*)&OCR1AL},
    {AVR_MCU_VCD_SYMBOL("OCR1AH"), .what = (void*)&OCR1AH},
};
AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A");

#define TICKS_PER_MS 2000u /* 16 MHz / 8 */
#define CLOCK_SELECT (1 << CS11)

/* (pulse width in timer ticks, frames to hold it) */
static const struct { uint16_t ticks; uint8_t frames; } steps[] = {
    {3000, 25}, /* 90 deg, 1.5 ms, 0.5 s */
    {2000, 40}, /* 0 deg, 1.0 ms, 0.8 s at the end angle: under the 1 s limit */
    {2500, 20}, /* 45 deg */
    {4000, 40}, /* 180 deg, 2.0 ms, 0.8 s */
    {3500, 20}, /* 135 deg */
    {3000, 25}, /* back to 90 deg */
};
#define STEP_COUNT (sizeof steps / sizeof steps[0])

static volatile uint8_t frames_left;
static volatile uint8_t step;

static void set_width(uint16_t ticks) {
  OCR1A = ticks - 1; /* the pin is high for OCR1A + 1 ticks */
#ifdef SIMAVR_TIMER1_WORKAROUND
  TCCR1B &= (uint8_t)~CLOCK_SELECT;
  TCCR1B |= CLOCK_SELECT;
#endif
}

/* TOP reached: the next frame starts. OCR1A written now takes effect at BOTTOM. */
ISR(TIMER1_OVF_vect) {
  if (frames_left && --frames_left) return;
  if (step + 1u >= STEP_COUNT) {
    TCCR1B = 0; /* timer off: the signal stops */
    step = STEP_COUNT;
    return;
  }
  ++step;
  PORTD = step;
  frames_left = steps[step].frames;
  set_width(steps[step].ticks);
}

int main(void) {
  DDRB = 1 << PB1;
  DDRD = 0xff;
  PORTD = 0;
  step = 0;
  frames_left = steps[0].frames;
  ICR1 = 20u * TICKS_PER_MS - 1;
  OCR1A = steps[0].ticks - 1;
  TCCR1A = (1 << COM1A1) | (1 << WGM11);             /* non-inverting, mode 14 */
  TCCR1B = (1 << WGM13) | (1 << WGM12) | CLOCK_SELECT;
  TIMSK1 = 1 << TOIE1;
  sei();
  while (step < STEP_COUNT) {
  }
  /* let the last pulse finish, then stop: simavr exits on sleep with interrupts off */
  cli();
  sleep_cpu();
  return 0;
}
