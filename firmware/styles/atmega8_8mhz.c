/*
 * atmega8_8mhz: an ATmega8 on its 8 MHz clock, as many hobby boards run it,
 * holding a servo at 90° with Timer1 fast PWM mode 14 on OC1A (PB1):
 * prescaler 8 gives 1 µs ticks, ICR1 = 19999 a 20 ms frame, OCR1A = 1499 a
 * 1.5 ms pulse, all written before the clock starts (the order simavr 1.6
 * draws correctly). The VCD does not say the clock; the ELF's .mmcu section
 * does (AVR_MCU(F_CPU, "atmega8")). Checked at the default 16 MHz, every
 * pulse is twice what the registers give: the tool must say which clock
 * makes them agree. Runs for about half a second.
 */
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "avr_mcu_section.h"
#include "timer1_traces.h"

AVR_MCU(F_CPU, "atmega8");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
TIMER1_TRACES;
AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A");

int main(void) {
  DDRB = 1 << PB1;
  ICR1 = 19999;
  OCR1A = 1499;
  TCCR1A = (1 << COM1A1) | (1 << WGM11);
  TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);
  for (volatile uint32_t i = 0; i < 200000ul; ++i) {
  }
  TCCR1B = 0;
  sleep_cpu();
}
