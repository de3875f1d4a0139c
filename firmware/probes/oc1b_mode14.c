/*
 * oc1b_mode14: Timer1 fast PWM mode 14 driving two servos, OC1A (PB1) at
 * 1.0 ms and OC1B (PB2) at 2.0 ms in one 20 ms frame (ICR1 = 39999,
 * prescaler 8 at 16 MHz), every register written before the clock starts.
 * Pins that simavr 1.6 draws OC1B as the chip does, so the register rule
 * judges OC1B against OCR1B, not OC1A's OCR1A. Runs for about 0.3 s.
 */
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("OCR1AL"), .what = (void*)&OCR1AL}, {AVR_MCU_VCD_SYMBOL("OCR1AH"), .what = (void*)&OCR1AH},
    {AVR_MCU_VCD_SYMBOL("OCR1BL"), .what = (void*)&OCR1BL}, {AVR_MCU_VCD_SYMBOL("OCR1BH"), .what = (void*)&OCR1BH},
    {AVR_MCU_VCD_SYMBOL("ICR1L"), .what = (void*)&ICR1L},   {AVR_MCU_VCD_SYMBOL("ICR1H"), .what = (void*)&ICR1H},
    {AVR_MCU_VCD_SYMBOL("TCCR1A"), .what = (void*)&TCCR1A}, {AVR_MCU_VCD_SYMBOL("TCCR1B"), .what = (void*)&TCCR1B},
};
AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A");
AVR_MCU_VCD_PORT_PIN('B', 2, "OC1B");

int main(void) {
  DDRB = (1 << PB1) | (1 << PB2);
  ICR1 = 39999;
  OCR1A = 1999;
  OCR1B = 3999;
  TCCR1A = (1 << COM1A1) | (1 << COM1B1) | (1 << WGM11);
  TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);
  _delay_ms(300);
  TCCR1B = 0;
  sleep_cpu();
}
