/*
 * usart_tx: what simavr 1.6 shows of a USART sending. The USART at 1 Mbps
 * (UBRR0 = 0, 16 MHz) sends one Dynamixel WRITE of Goal Position 500, the
 * e-Manual's REG_WRITE example's value (FF FF 01 05 03 1E F4 01 E3), each
 * byte written as soon as UDRE0 says the data register is free. Traced: the
 * TXD pin (PD1), UDR0 at every write, UDRE0, and GPIOR0 (1 while sending).
 * Pins that the pin never moves (simavr does not draw the USART's output on
 * PD1) and that the writes come about 11.4 µs apart, where the chip sends a
 * byte in 10 µs (10 bits at 1 Mbps).
 */
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/interrupt.h>
#include <stdint.h>
#include <util/delay.h>

#include "avr_mcu_section.h"

AVR_MCU(F_CPU, "atmega328p");
AVR_MCU_VCD_FILE("servo.vcd", 1000);
const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {
    {AVR_MCU_VCD_SYMBOL("UDR0"), .what = (void*)&UDR0},
    {AVR_MCU_VCD_SYMBOL("UDRE0"), .mask = (1 << UDRE0), .what = (void*)&UCSR0A},
    {AVR_MCU_VCD_SYMBOL("SENDING"), .what = (void*)&GPIOR0},
};
AVR_MCU_VCD_PORT_PIN('D', 1, "TXD");

static void put(uint8_t b) {
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  UDR0 = b;
}

int main(void) {
  DDRD = 1 << PD1;
  PORTD = 1 << PD1; /* the idle level, before the USART takes the pin */
  UBRR0 = 0;
  UCSR0B = 1 << TXEN0;
  UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
  _delay_us(50);
  GPIOR0 = 1;
  static const uint8_t packet[] = {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x1E, 0xF4, 0x01, 0xE3};
  for (uint8_t i = 0; i < sizeof packet; ++i) put(packet[i]);
  _delay_us(100);
  GPIOR0 = 0;
  cli();
  sleep_cpu();
}
