/*
 * timer1_capt: Timer1 mode 14 with the input-capture interrupt enabled
 * (TICIE1/ICIE1), which the chip raises at every TOP in modes 12 and 14
 * (ICF1 is set when TCNT1 reaches ICR1): firmware that counts frames or
 * loads the next OCR1A from TIMER1_CAPT does so 50 times a second. The
 * interrupt counts into GPIOR0, traced beside the pin. Pins that simavr 1.6
 * never raises it (GPIOR0 stays 0 while OC1A draws its frames). Runs 0.2 s.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("CAPTURES"), .what = (void*)&GPIOR0},
};
AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A");

ISR(TIMER1_CAPT_vect) { ++GPIOR0; }

int main(void) {
  DDRB = 1 << PB1;
  ICR1 = 39999;
  OCR1A = 2999;
  TCCR1A = (1 << COM1A1) | (1 << WGM11);
  TIMSK1 = 1 << ICIE1;
  TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);
  sei();
  _delay_ms(200);
  TCCR1B = 0;
  cli();
  sleep_cpu();
}
