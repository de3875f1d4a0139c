/*
 * mode14_icr_late: Timer1 fast PWM mode 14 (TOP = ICR1) set up in the order
 * much published code uses — the clock started first (TCCR1B with CS11),
 * ICR1 written after it. On the real ATmega328P this makes the usual servo
 * frame: 1.5 ms every 20 ms on OC1A. simavr 1.6 draws nothing on OC1A in
 * this order, so the simulator's pin and the chip's disagree: servoscope
 * must name the artefact once and judge the chip's pin, which passes.
 * Runs for about 0.45 s, then stops.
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

static volatile uint8_t frames;

ISR(TIMER1_OVF_vect) { ++frames; }

int main(void) {
  DDRB = 1 << PB1;
  OCR1A = 2999; /* 1.5 ms */
  TCCR1A = (1 << COM1A1) | (1 << WGM11);
  TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11); /* the clock first … */
  ICR1 = 39999;                                       /* … then TOP: 20 ms */
  TIMSK1 = 1 << TOIE1;
  sei();
  _delay_ms(450); /* simavr 1.6 never raises the overflow here either: time the run by cycles */
  TCCR1B = 0;
  cli();
  sleep_cpu();
}
