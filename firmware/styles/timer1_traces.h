/*
 * The Timer1 registers every style traces into its VCD, as a user tracing
 * "everything about Timer1" would: OCR1A, ICR1 and the two control
 * registers, which servoscope's register rule and the chip's pin read.
 */
#pragma once
#include <avr/io.h>

#include "avr_mcu_section.h"

#define TIMER1_TRACES                                                                                      \
  const struct avr_mmcu_vcd_trace_t _traces[] _MMCU_ = {                                                  \
      {AVR_MCU_VCD_SYMBOL("OCR1AL"), .what = (void*)&OCR1AL}, {AVR_MCU_VCD_SYMBOL("OCR1AH"), .what = (void*)&OCR1AH}, \
      {AVR_MCU_VCD_SYMBOL("ICR1L"), .what = (void*)&ICR1L},   {AVR_MCU_VCD_SYMBOL("ICR1H"), .what = (void*)&ICR1H},   \
      {AVR_MCU_VCD_SYMBOL("TCCR1A"), .what = (void*)&TCCR1A}, {AVR_MCU_VCD_SYMBOL("TCCR1B"), .what = (void*)&TCCR1B}, \
  }
