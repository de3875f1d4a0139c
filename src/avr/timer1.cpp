#include "servoscope/avr/timer1.hpp"

namespace servoscope {

std::optional<T1Reg> timer1_register(std::string_view n) {
  if (n == "TCCR1A") return T1Reg::tccr1a;
  if (n == "TCCR1B") return T1Reg::tccr1b;
  if (n == "OCR1AL") return T1Reg::ocr1al;
  if (n == "OCR1AH") return T1Reg::ocr1ah;
  if (n == "ICR1L") return T1Reg::icr1l;
  if (n == "ICR1H") return T1Reg::icr1h;
  return std::nullopt;
}

int Timer1Regs::prescaler() const {
  switch (tccr1b & 7) {
    case 1: return 1;
    case 2: return 8;
    case 3: return 64;
    case 4: return 256;
    case 5: return 1024;
    default: return 0;  // stopped, or an external clock
  }
}

void Timer1Regs::write(T1Reg r, std::uint8_t v) {
  switch (r) {
    case T1Reg::tccr1a: tccr1a = v; break;
    case T1Reg::tccr1b: tccr1b = v; break;
    // 16-bit registers: the high byte goes to TEMP, the low byte write commits both
    case T1Reg::ocr1ah: ocr1ah_temp = v; break;
    case T1Reg::ocr1al: ocr1a = static_cast<std::uint16_t>(ocr1ah_temp << 8 | v); break;
    case T1Reg::icr1h: icr1h_temp = v; break;
    case T1Reg::icr1l: icr1 = static_cast<std::uint16_t>(icr1h_temp << 8 | v); break;
  }
}

}  // namespace servoscope
