/*
 * corridor_rp2040: the seed paper's corridor controller (the same
 * corridor_control.h, corridor_decide.h and generated state table as the
 * AVR build) on a Raspberry Pi Pico's RP2040, bare metal, for rp2040js.
 *
 * The servo is on GPIO0, driven by PWM slice 0 channel A; the state is on
 * GPIO2..GPIO5 (bit 0 on GPIO2). clk_sys is 125 MHz; DIV = 62 + 8/16 makes
 * the slice count 0.5 µs ticks, the AVR build's Timer1 tick, so the state
 * table's widths serve both; TOP = 39999 wraps every 20 ms. CC holds the
 * pulse's width in ticks: the pin is high while the counter is below CC.
 * CC is double-buffered and latched at the wrap (§4.5.2.2), as OCR1A is at
 * the AVR's BOTTOM: a width written just after a wrap reaches the pin one
 * frame later, two frames from decision to pin.
 *
 * Each wrap raises the slice's INTR bit; the firmware polls it (no NVIC),
 * clears it, and runs one frame of the controller. The run ends with the
 * scripted corridor: the slice is disabled and the core waits.
 *
 * Variants for the tests (-D…):
 *   FAULT_STATE_TABLE  state 5 commands 2.2 ms (corridor_control.h) → state-width, pulse-width
 *   PH_CORRECT         the slice in phase-correct mode, TOP halved for the same
 *                      20 ms: on the chip the same pulses, centred; rp2040js
 *                      never raises the pin in this mode (docs/rp2040js.md)
 */
#include <stdint.h>

#include "rp2040_regs.h"

#define SERVO_GPIO 0u
#define SERVO_SLICE 0u
#define STATE_GPIO 2u

#include "corridor_control.h"

static corridor_ctl ctl;

#ifdef PH_CORRECT
static void hal_write_ocr1a(uint16_t ticks) { PWM_CC(SERVO_SLICE) = ticks / 2u; /* each half of the period */ }
#else
static void hal_write_ocr1a(uint16_t ticks) { PWM_CC(SERVO_SLICE) = ticks; /* channel A, bits 15:0 */ }
#endif
/* One store: the four bits change together. (A clear, then a set, showed
 * every frame as a 32 ns state 0 between two states: servoscope saw each
 * frame as a state change, and judged none.) */
static void hal_write_portd(uint8_t state) {
  SIO_GPIO_OUT_XOR = (SIO_GPIO_OUT ^ ((uint32_t)(state & 0xfu) << STATE_GPIO)) & (0xfu << STATE_GPIO);
}
static void hal_stop_timer(void) { PWM_CSR(SERVO_SLICE) = 0; }

int main(void) {
  /* out of reset: the pads, the GPIO muxes and the PWM */
  const uint32_t need = RESET_IO_BANK0 | RESET_PADS_BANK0 | RESET_PWM;
  RESETS_RESET_CLR = need;
  while ((RESETS_RESET_DONE & need) != need) {
  }
  for (uint32_t i = 0; i < 4; ++i) GPIO_CTRL(STATE_GPIO + i) = FUNCSEL_SIO;
  SIO_GPIO_OE_SET = 0xfu << STATE_GPIO;
  hal_write_portd(0); /* state 0: no decision yet */
  GPIO_CTRL(SERVO_GPIO) = FUNCSEL_PWM;

  corridor_init(&ctl);
  PWM_DIV(SERVO_SLICE) = PWM_DIV_OF(62, 8); /* 125 MHz / 62.5: 0.5 µs ticks */
#ifdef PH_CORRECT
  /* up and down: a period of 2 (TOP + 1) ticks, high while below CC both ways */
  PWM_TOP(SERVO_SLICE) = SPEC_FRAME_TICKS / 2 - 1;
  PWM_CC(SERVO_SLICE) = ctl.current_ticks / 2;
  PWM_CSR(SERVO_SLICE) = PWM_CSR_EN | PWM_CSR_PH_CORRECT;
#else
  PWM_TOP(SERVO_SLICE) = SPEC_FRAME_TICKS - 1;
  PWM_CC(SERVO_SLICE) = ctl.current_ticks;
  PWM_CSR(SERVO_SLICE) = PWM_CSR_EN;
#endif
  while (!ctl.done) {
    while (!(PWM_INTR & (1u << SERVO_SLICE))) {
    }
    PWM_INTR = 1u << SERVO_SLICE; /* write 1 to clear */
    corridor_on_top(&ctl);
  }
  for (;;) __asm__ volatile("wfi");
}

/* The start-up the bootrom and crt0 would do: .data copied, .bss zeroed. */
extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;
void reset_handler(void) {
  for (uint32_t *d = &__data_start, *s = &__data_load; d < &__data_end;) *d++ = *s++;
  for (uint32_t* b = &__bss_start; b < &__bss_end;) *b++ = 0;
  main();
  for (;;) {
  }
}
static void fault(void) {
  for (;;) {
  }
}
__attribute__((section(".vectors"), used)) static const void* const vectors[16] = {
    &__stack_top, (void*)reset_handler, (void*)fault, (void*)fault,
};
