/*
 * timer2_fast_oc2a: the ATmega328P's 8-bit Timer2 as a servo timer, the way
 * Arduino sketches free Timer1: fast PWM (TOP = 0xFF) at prescaler 1024,
 * OCR2A = 23 giving 24 ticks of 64 µs (1.536 ms) every 256 (16.384 ms, a
 * 61 Hz frame that an 8-bit timer at 16 MHz cannot stretch to 20 ms).
 * Pins that simavr 1.6 draws Timer2's fast PWM on OC2A (PB3) as the chip
 * does: the register rule passes, and the frame is judged by the spec.
 */
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("OCR2A"), .what = (void*)&OCR2A},
    {AVR_MCU_VCD_SYMBOL("TCCR2A"), .what = (void*)&TCCR2A},
    {AVR_MCU_VCD_SYMBOL("TCCR2B"), .what = (void*)&TCCR2B},
};
AVR_MCU_VCD_PORT_PIN('B', 3, "OC2A");

int main(void) {
  DDRB = 1 << PB3;
  OCR2A = 23;
  TCCR2A = (1 << COM2A1) | (1 << WGM21) | (1 << WGM20);
  TCCR2B = (1 << CS22) | (1 << CS21) | (1 << CS20);
  _delay_ms(300);
  TCCR2B = 0;
  sleep_cpu();
}
