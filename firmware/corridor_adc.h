/* The corridor's six distances from the ATmega328P's ADC, for the closed
 * loop (-DCORRIDOR_LIVE; scripts/corridor, docs/corridor.md): channels
 * ADC0..ADC5 (PC0..PC5) are s1..s6, each a ranger's analog output of 10 mV
 * per cm against AVCC = 5 V. Shared by the PWM and the Dynamixel firmware. */
#ifndef CORRIDOR_ADC_H
#define CORRIDOR_ADC_H
#include <avr/io.h>
#include <stdint.h>

static inline void corridor_adc_init(void) {
  ADCSRA = (1 << ADEN) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0); /* on, clk / 128 */
  DIDR0 = 0x3f;                                                        /* ADC0..5: no digital input */
}

/* One conversion of channel `ch`: 10 bits of Vin / AVCC, at 125 kHz (16 MHz
 * / 128), 13 ADC clocks, 104 µs. */
static inline uint16_t corridor_adc_read(uint8_t ch) {
  ADMUX = (1 << REFS0) | ch; /* AVCC reference */
  ADCSRA |= 1 << ADSC;
  while (ADCSRA & (1 << ADSC)) {
  }
  return ADC;
}

/* 10 mV per cm: cm = ADC × 5000 mV / 1024 / 10, rounded, held to 255 */
static inline void corridor_adc_read_cm(uint8_t cm[6]) {
  for (uint8_t i = 0; i < 6; ++i) {
    const uint32_t v = ((uint32_t)corridor_adc_read(i) * 500u + 512u) / 1024u;
    cm[i] = v > 255 ? 255 : (uint8_t)v;
  }
}

#endif
