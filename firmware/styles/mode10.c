/*
 * mode10: Timer1 phase-correct PWM mode 10 (TOP = ICR1), as servo code that
 * wants symmetric pulses writes it: prescaler 8 gives 0.5 µs ticks, the
 * counter runs up to ICR1 = 20000 and back down, a 20 ms frame; OCR1A = 1500
 * gives a 1.5 ms pulse centred on BOTTOM. Everything is written before the
 * clock starts. The real ATmega328P draws it; simavr 1.6 does not toggle
 * OC1A in mode 10 at all. Runs for about half a second.
 */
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
  DDRB = 1 << PB1;
  ICR1 = 20000;
  OCR1A = 1500;
  TCCR1A = (1 << COM1A1) | (1 << WGM11);               /* non-inverting, WGM 10 = 0b1010 */
  TCCR1B = (1 << WGM13) | (1 << CS11);
  _delay_ms(500);
  TCCR1B = 0;
  sleep_cpu();
}
