/*
 * corridor: the reference servo controller of the seed paper's robot, for an
 * ATmega328P at 16 MHz under simavr.
 *
 * Each 20 ms frame, the Timer1 overflow (TOP) first writes to OCR1A the width
 * decided in the previous frame, then reads the six ultrasonic distances
 * (here a scripted corridor, corridor_scenario.h), runs the Para-analyzer
 * from the shared header (include/servoscope/para/para_analyzer.h) and writes the
 * new state number on PORTD; its width goes out at the next TOP. (Writing
 * first keeps the simulator work-around below at a fixed point of the
 * frame, before the slow 64-bit arithmetic of the decision.) Timer1
 * runs Fast PWM mode 14 (TOP = ICR1 = 39999) with prescaler 8: 0.5 µs ticks,
 * the pulse on OC1A (PB1). The widths come from corridor_states.h, generated
 * from specs/corridor-robot.toml by `servoscope spec --c-header`.
 *
 * On the real chip OCR1A is double-buffered and copied at BOTTOM, so a width
 * written at TOP reaches the pin one frame later: two frames from decision to
 * pin, within the spec's latency_periods = 2. simavr 1.6 never re-reads OCR1A
 * in mode 14; -DSIMAVR_TIMER1_WORKAROUND stops and restarts the Timer1 clock
 * after a write that changes it, so that it does (in the same frame, with
 * that pulse and its frame a few µs long). Without it the simulation shows
 * the first width forever, which is the simulator's bug, not the firmware's.
 *
 * Faults for the tests, one at a time (-DFAULT_…):
 *   FAULT_PRESCALER   prescaler 64: 160 ms frames, 25 of them  → period, frame-gap
 *   FAULT_STATE_TABLE state 5 commands 2.2 ms                → state-width, pulse-width
 *   FAULT_END_DWELL   left turns (7–10) saturate at 0°       → end-dwell
 *   FAULT_TIMER_STOP  the timer stops for 100 ms mid-run     → frame-gap
 *   FAULT_UNBUFFERED  CTC mode 4 toggling OC1A, each compare loading the next
 *                     phase's length; a new width is written to OCR1A at once,
 *                     in the middle of the frame's low phase, though CTC does
 *                     not buffer OCR1A: that frame is cut short, a double
 *                     pulse                                 → period
 * and a scenario (-DSCENARIO_FLIP, corridor_scenario.h) whose evidence flips
 * between states 5 and 7 every two frames, faster than an SG90 can turn
 *                                                           → reach (the horn model)
 *
 * -DCORRIDOR_LIVE builds it for the closed loop (scripts/corridor,
 * docs/corridor.md): the six distances come from the ADC, channels ADC0..ADC5
 * (PC0..PC5) for s1..s6, each a ranger's analog output of 10 mV per cm
 * against AVCC = 5 V, read once a frame at TOP; the CPU sleeps (idle)
 * between interrupts; the loop writes the VCD, so the firmware declares no
 * traces.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"
#include "corridor_decide.h"
#include "corridor_scenario.h"

AVR_MCU(F_CPU, "atmega328p");
#ifndef CORRIDOR_LIVE
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("PORTD"), .what = (void*)&PORTD},
    {AVR_MCU_VCD_SYMBOL("OCR1AL"), .what = (void*)&OCR1AL},
    {AVR_MCU_VCD_SYMBOL("OCR1AH"), .what = (void*)&OCR1AH},
    {AVR_MCU_VCD_SYMBOL("ICR1L"), .what = (void*)&ICR1L},
    {AVR_MCU_VCD_SYMBOL("ICR1H"), .what = (void*)&ICR1H},
    {AVR_MCU_VCD_SYMBOL("TCCR1A"), .what = (void*)&TCCR1A},
    {AVR_MCU_VCD_SYMBOL("TCCR1B"), .what = (void*)&TCCR1B},
};
AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A");
#endif

#ifdef FAULT_PRESCALER
#define CLOCK_SELECT ((1 << CS11) | (1 << CS10))
#else
#define CLOCK_SELECT (1 << CS11)
#endif

#include "corridor_control.h"

static corridor_ctl ctl;
static volatile uint8_t stop_request;

static void hal_write_ocr1a(uint16_t ticks) {
  OCR1A = ticks - 1; /* the pin is high for OCR1A + 1 ticks */
#if defined(SIMAVR_TIMER1_WORKAROUND) && !defined(FAULT_UNBUFFERED)
  TCCR1B &= (uint8_t)~CLOCK_SELECT;
  TCCR1B |= CLOCK_SELECT;
#endif
}

static void hal_write_portd(uint8_t state) { PORTD = state; }
static void hal_stop_timer(void) { TCCR1B = 0; }

#ifdef CORRIDOR_LIVE
#include "corridor_adc.h"
static void hal_read_cm(uint8_t cm[6]) { corridor_adc_read_cm(cm); }
#endif

#ifdef FAULT_UNBUFFERED
static volatile uint8_t phase_high;

/* Each compare match has just toggled OC1A: load the length of the phase it began. */
ISR(TIMER1_COMPA_vect) {
  phase_high ^= 1;
  if (phase_high) {
    OCR1A = ctl.current_ticks - 1;
  } else {
    OCR1A = SPEC_FRAME_TICKS - ctl.current_ticks - 1;
    corridor_on_top(&ctl); /* its hal_write_ocr1a lands in this low phase */
  }
}
#else
ISR(TIMER1_OVF_vect) {
  corridor_on_top(&ctl);
#ifdef FAULT_PRESCALER
  /* Its frames are 160 ms, and the fault shows in the first: 25 of them
     (4 s, the corridor's length at 20 ms) end the run, where the whole
     scenario would make it the suite's longest (34 s simulated, 26 s of
     simavr). */
  if (ctl.frames == 25) {
    hal_stop_timer(); /* as the scenario's own end does */
    ctl.done = 1;
  }
#endif
#ifdef FAULT_TIMER_STOP
  if (ctl.frames == 100) stop_request = 1;
#endif
}
#endif

int main(void) {
  DDRB = 1 << PB1;
  DDRD = 0xff;
  PORTD = 0; /* state 0: no decision yet */
  corridor_init(&ctl);
#ifdef FAULT_UNBUFFERED
  OCR1A = 99; /* a short first low phase, then the first pulse */
  TCCR1A = 1 << COM1A0;                 /* toggle OC1A on compare match */
  TCCR1B = (1 << WGM12) | CLOCK_SELECT; /* mode 4: CTC, TOP = OCR1A */
  TIMSK1 = 1 << OCIE1A;
#else
  ICR1 = SPEC_FRAME_TICKS - 1;
  OCR1A = ctl.current_ticks - 1;
  TCCR1A = (1 << COM1A1) | (1 << WGM11); /* non-inverting, mode 14 */
  TCCR1B = (1 << WGM13) | (1 << WGM12) | CLOCK_SELECT;
  TIMSK1 = 1 << TOIE1;
#endif
#ifdef CORRIDOR_LIVE
  corridor_adc_init();
  sei();
  set_sleep_mode(SLEEP_MODE_IDLE); /* Timer1 and the ADC run on */
  for (;;) sleep_mode();
#endif
  sei();
  while (!*(volatile uint8_t*)&ctl.done) { /* set by the interrupt */
    if (stop_request) {
      stop_request = 0;
      TCCR1B &= (uint8_t)~CLOCK_SELECT; /* the timer stops: no pulses */
      _delay_ms(100);
      TCCR1B |= CLOCK_SELECT;
    }
  }
  cli();
  sleep_cpu();
  return 0;
}
