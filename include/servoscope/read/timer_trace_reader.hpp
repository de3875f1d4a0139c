// Firmware timer traces: the register writes firmware (or a host build of it
// with a logging timer HAL) makes, from which the OC1A pin is reconstructed
// with the semantics of the real chip (timer_pin.hpp). Format, documented in
// docs/timer-trace.md:
//   # servoscope timer-trace 1
//   # timer atmega328p timer1
//   # clock_hz 16000000
//   # signals PORTD                (other 8-bit registers the trace logs)
//   cycle,register,value
//   0,ICR1,39999
//   0,TCCR1A,0x82
// Registers: TCCR1A, TCCR1B, OCR1A and ICR1 (16-bit, written whole), OCR1AH,
// OCR1AL, ICR1H, ICR1L, and those named in `# signals`. Values are decimal or
// 0x hexadecimal; cycles never go back. The trace ends at its last row.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <memory>
#include <string>
#include <string_view>

#include "servoscope/read/capture.hpp"
#include "servoscope/base/diagnostic.hpp"

namespace servoscope {

bool looks_like_timer_trace(std::string_view head);
std::unique_ptr<Reader> make_timer_trace_reader(std::string file, CaptureSink& sink, Warnings& warnings);

}  // namespace servoscope
