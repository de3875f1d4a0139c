/*
 * atmega8_8mhz: an ATmega8 on its 8 MHz clock, as many hobby boards run it,
 * holding a servo at 90° with its 8-bit Timer2 on OC2 (PB3), the way one
 * drives a servo from a timer too short for a 20 ms frame: CTC mode with
 * the output toggled on each compare match (COM20), and the compare
 * interrupt loading the next half — OCR2 = 11 for a high time of 12 ticks
 * of 128 µs (prescaler 1024: 1.536 ms), OCR2 = 143 for 144 ticks low
 * (18.432 ms): a frame of 19.968 ms. The VCD does not say the clock; the
 * ELF's .mmcu section does (AVR_MCU(F_CPU, "atmega8")). Checked at the
 * default 16 MHz, every pulse is twice what the registers give: the tool
 * must say which clock makes them agree. Runs for about half a second.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega8");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("OCR2"), .what = (void*)&OCR2},
    {AVR_MCU_VCD_SYMBOL("TCCR2"), .what = (void*)&TCCR2},
};
AVR_MCU_VCD_PORT_PIN('B', 3, "OC2");

enum { HIGH_TICKS = 12, FRAME_TICKS = 156 }; /* 1.536 ms of 19.968 ms at 128 µs a tick */

/* OC2 has just toggled: load the length of the half that begins */
ISR(TIMER2_COMP_vect) { OCR2 = (PINB & (1 << PB3)) ? HIGH_TICKS - 1 : FRAME_TICKS - HIGH_TICKS - 1; }

int main(void) {
  DDRB = 1 << PB3;
  OCR2 = FRAME_TICKS - HIGH_TICKS - 1; /* start with the low half */
  TIMSK = 1 << OCIE2;
  TCCR2 = (1 << WGM21) | (1 << COM20) | (1 << CS22) | (1 << CS21) | (1 << CS20);
  sei();
  _delay_ms(500);
  TCCR2 = 0;
  cli();
  sleep_cpu();
}
