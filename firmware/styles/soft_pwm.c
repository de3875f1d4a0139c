/*
 * soft_pwm: a servo driven in software, as much published firmware does it.
 * An ATmega328P at 16 MHz runs Timer1 in CTC mode (WGM 4, TOP = OCR1A) with
 * the compare-match interrupt; the ISR raises PB5, then lowers it one pulse
 * width later, and waits out the rest of the 20 ms frame. TCCR1A is never
 * written, so COM1A stays 00: OC1A is not connected and the pin is a plain
 * port bit. The Timer1 registers are traced all the same, as a user tracing
 * "everything about Timer1" would: servoscope must not judge PB5 by the
 * OC1A waveform those registers describe.
 *
 * Widths: 1.5 ms for 25 frames, 1.0 ms for 25, 2.0 ms for 25, then it stops.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("OCR1AL"), .what = (void*)&OCR1AL},
    {AVR_MCU_VCD_SYMBOL("OCR1AH"), .what = (void*)&OCR1AH},
    {AVR_MCU_VCD_SYMBOL("TCCR1A"), .what = (void*)&TCCR1A},
    {AVR_MCU_VCD_SYMBOL("TCCR1B"), .what = (void*)&TCCR1B},
};
AVR_MCU_VCD_PORT_PIN('B', 5, "PB5");

#define TICKS_PER_US 2u /* 16 MHz / 8 */
#define FRAME_US 20000u

static const uint16_t widths_us[] = {1500, 1000, 2000};
static volatile uint8_t step, frames = 25, high;
static volatile uint8_t done;

ISR(TIMER1_COMPA_vect) {
  const uint16_t w = widths_us[step];
  if (!high) {
    if (done) return;
    PORTB |= 1 << PB5;
    OCR1A = w * TICKS_PER_US - 1;
    high = 1;
  } else {
    PORTB &= (uint8_t)~(1 << PB5);
    OCR1A = (FRAME_US - w) * TICKS_PER_US - 1;
    high = 0;
    if (--frames == 0) {
      frames = 25;
      if (++step == sizeof widths_us / sizeof widths_us[0]) done = 1;
    }
  }
}

int main(void) {
  DDRB = 1 << PB5;
  OCR1A = 1000u * TICKS_PER_US - 1; /* the first frame starts 1 ms in */
  TCCR1B = (1 << WGM12) | (1 << CS11); /* CTC, clk/8; TCCR1A untouched */
  TIMSK1 = 1 << OCIE1A;
  sei();
  while (!done) {
  }
  TCCR1B = 0;
  cli();
  sleep_cpu();
}
