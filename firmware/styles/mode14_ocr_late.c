/*
 * mode14_ocr_late: Timer1 fast PWM mode 14 (TOP = ICR1) with the servo's
 * width, OCR1A, rewritten after the clock starts as the servo moves (1.5 ms,
 * then 1.0 ms, then 2.0 ms, half a second each), the way firmware written for
 * the real chip does it. The real ATmega328P latches each new OCR1A at the
 * next BOTTOM; simavr 1.6 never re-reads OCR1A in mode 14, so its pin keeps
 * the first width (1.5 ms) for good. servoscope must name that artefact once
 * and judge the chip's pin, which is right.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"
#include "timer1_traces.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
TIMER1_TRACES;
AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A");

int main(void) {
  static const uint16_t widths[] = {2999, 1999, 3999}; /* 1.5, 1.0, 2.0 ms at 0.5 µs ticks */
  DDRB = 1 << PB1;
  ICR1 = 39999; /* 20 ms */
  OCR1A = widths[0];
  TCCR1A = (1 << COM1A1) | (1 << WGM11);
  TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);
  _delay_ms(500);
  for (uint8_t i = 1; i < 3; ++i) {
    OCR1A = widths[i]; /* the clock runs: the chip takes it at the next BOTTOM */
    _delay_ms(500);
  }
  TCCR1B = 0;
  cli();
  sleep_cpu();
}
