// Echoes a servo signal simavr feeds in on PD2 (from a VCD given with
// `simavr --input`, signal `iogD_2`) to PB0, which simavr traces as ECHO.
// It shows that a VCD servoscope generates drives a simulated chip: the
// echoed pulses must measure as the generated ones, to the loop's few cycles.
// Runs for RUN_OVERFLOWS Timer1 overflows (262 ms each at /64), then sleeps,
// which ends the simulation.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("echo.vcd", 1000);

const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("ECHO"), .mask = _BV(0), .what = (void*)&PORTB},
};

#ifndef RUN_OVERFLOWS
#define RUN_OVERFLOWS 4
#endif

int main(void) {
  DDRB = _BV(0);
  TCCR1B = _BV(CS11) | _BV(CS10);  // clk/64: an overflow every 262.144 ms
  uint8_t overflows = 0;
  while (overflows < RUN_OVERFLOWS) {
    if (PIND & _BV(2))
      PORTB = _BV(0);
    else
      PORTB = 0;
    if (TIFR1 & _BV(TOV1)) {
      TIFR1 = _BV(TOV1);
      ++overflows;
    }
  }
  cli();
  sleep_enable();
  sleep_cpu();
}
