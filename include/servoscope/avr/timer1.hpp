// ATmega Timer1's registers as firmware writes them; timer1_pin.hpp turns
// them into the OC1A waveform.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_AVR
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <string_view>

namespace servoscope {

enum class T1Reg : std::uint8_t { tccr1a, tccr1b, ocr1al, ocr1ah, icr1l, icr1h };
std::optional<T1Reg> timer1_register(std::string_view name);  // simavr's trace names

struct Timer1Regs {
  std::uint8_t tccr1a = 0, tccr1b = 0;
  std::uint16_t ocr1a = 0, icr1 = 0;
  std::uint8_t ocr1ah_temp = 0, icr1h_temp = 0;  // the high byte waits for the low byte write
  int wgm() const { return ((tccr1b >> 3) & 3) << 2 | (tccr1a & 3); }
  int com1a() const { return (tccr1a >> 6) & 3; }
  int prescaler() const;  // CPU cycles per tick, 0 when stopped or external
  void write(T1Reg r, std::uint8_t v);
};

}  // namespace servoscope
