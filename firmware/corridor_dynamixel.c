/*
 * corridor_dynamixel: the seed paper's corridor controller driving the
 * seed's own servo, a ROBOTIS Dynamixel AX-12A, over the ATmega328P's USART
 * at 1 Mbps (16 MHz, U2X0 = 0, UBRR0 = 0: 16 MHz / 16), under simavr.
 *
 * Every 20 ms (Timer1 CTC, OCR1A = 39999 at prescaler 8) the six distances
 * of the scripted corridor (corridor_scenario.h) go through the same
 * Para-analyzer as the PWM controller (corridor_decide.h); the state goes to
 * PORTD and the state's goal position (corridor_dynamixel_states.h,
 * generated from specs/corridor-dynamixel.toml by `servoscope spec
 * --c-header`) goes to servo ID 1 as a Protocol 1.0 WRITE of Goal Position:
 *   FF FF ID 05 03 1E lo hi ~(ID + 05 + 03 + 1E + lo + hi)
 *
 * simavr 1.6 does not draw the TX pin (PD1 stays at its port level while
 * the USART sends); it can trace the data register, UDR0, at every write
 * (docs/simavr.md). servoscope reads that trace as the bytes, timed as the
 * USART sends them at the spec's baud.
 *
 * Fault for the tests (-DFAULT_STATE7): state 7 commands 120° (position
 * 409, state 8's) instead of its 90° (307)          → state-position in state 7 only
 *
 * -DCORRIDOR_LIVE builds it for the closed loop (scripts/corridor --firmware
 * dynamixel, docs/corridor.md): the distances from the ADC (corridor_adc.h),
 * no scripted end, the CPU asleep (idle) between frames; the loop writes the
 * VCD, so the firmware declares no traces.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>

#include "avr_mcu_section.h"
#include "corridor_decide.h"
#include "corridor_dynamixel_states.h"
#include "corridor_scenario.h"

AVR_MCU(F_CPU, "atmega328p");
#ifdef CORRIDOR_LIVE
#include "corridor_adc.h"
#else
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("PORTD"), .what = (void*)&PORTD},
    {AVR_MCU_VCD_SYMBOL("UDR0"), .what = (void*)&UDR0},
};
#endif

static volatile uint8_t tick;

ISR(TIMER1_COMPA_vect) { tick = 1; }

static void put(uint8_t b) {
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  UDR0 = b;
}

static void write_goal(uint8_t id, uint16_t position) {
  const uint8_t lo = (uint8_t)(position & 0xFF), hi = (uint8_t)(position >> 8);
  const uint8_t sum = (uint8_t)(id + 0x05 + 0x03 + 0x1E + lo + hi);
  put(0xFF);
  put(0xFF);
  put(id);
  put(0x05); /* LENGTH: instruction, 3 parameters, checksum */
  put(0x03); /* WRITE */
  put(0x1E); /* Goal Position, address 30 (low byte first) */
  put(lo);
  put(hi);
  put((uint8_t)~sum);
}

static uint16_t position_of(uint8_t state) {
#ifdef FAULT_STATE7
  if (state == 7) return 409;
#endif
  return spec_state_position[state];
}

int main(void) {
  DDRD = 0xff;
  PORTD = 0; /* state 0: no decision yet */
  UBRR0 = 0;
  UCSR0A = 0;
  UCSR0B = 1 << TXEN0;
  UCSR0C = (1 << UCSZ01) | (1 << UCSZ00); /* 8N1 */
  OCR1A = (uint16_t)(SPEC_DXL_UPDATE_US * 2 - 1); /* 0.5 us ticks */
  TCCR1B = (1 << WGM12) | (1 << CS11);            /* CTC, prescaler 8 */
  TIMSK1 = 1 << OCIE1A;
  sei();
#ifdef CORRIDOR_LIVE
  corridor_adc_init();
  set_sleep_mode(SLEEP_MODE_IDLE);
  for (;;) {
    /* asleep until the frame's interrupt (checked with interrupts off, so
     * that it cannot come between the check and the sleep) */
    cli();
    while (!tick) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
      cli();
    }
    tick = 0;
    sei();
    uint8_t cm[6];
    corridor_adc_read_cm(cm);
    const uint8_t state = corridor_decide(cm);
    PORTD = state;
    write_goal(SPEC_DXL_ID, position_of(state));
  }
#endif
  uint8_t segment = 0, frames_left = corridor_scenario[0].frames;
  while (segment < CORRIDOR_SEGMENTS) {
    while (!tick) {
    }
    tick = 0;
    const uint8_t state = corridor_decide(corridor_scenario[segment].cm);
    PORTD = state;
    write_goal(SPEC_DXL_ID, position_of(state));
    if (--frames_left == 0 && ++segment < CORRIDOR_SEGMENTS) frames_left = corridor_scenario[segment].frames;
  }
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  cli();
  sleep_cpu();
  return 0;
}
