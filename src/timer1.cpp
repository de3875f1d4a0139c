#include "servoscope/timer1.hpp"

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

std::optional<std::int64_t> Timer1Regs::high_cycles() const {
  const int n = prescaler();
  if (n == 0) return std::nullopt;
  const int mode = wgm(), com = com1a();
  std::int64_t top = 0;
  switch (mode) {
    case 5: case 1: top = 0xff; break;
    case 6: case 2: top = 0x1ff; break;
    case 7: case 3: top = 0x3ff; break;
    case 8: case 10: case 12: case 14: top = icr1; break;
    case 9: case 11: case 15: case 4: top = ocr1a; break;
    case 0: top = 0xffff; break;
    default: return std::nullopt;
  }
  std::int64_t ticks = 0;
  switch (mode) {
    case 5: case 6: case 7: case 14: case 15:  // fast PWM
      if (com == 2) ticks = ocr1a >= top ? 0 : ocr1a + 1;
      else if (com == 3) ticks = ocr1a >= top ? 0 : top - ocr1a;
      else return std::nullopt;
      break;
    case 1: case 2: case 3: case 8: case 9: case 10: case 11:  // phase (and frequency) correct
      if (com == 2) ticks = 2 * std::int64_t{ocr1a};
      else if (com == 3) ticks = 2 * (top - ocr1a);
      else return std::nullopt;
      break;
    default:  // normal and CTC: toggle on compare match
      if (com != 1) return std::nullopt;
      ticks = top + 1;
  }
  if (ticks <= 0) return std::nullopt;
  return ticks * n;
}

void Timer1History::write(Tick t, T1Reg r, std::uint8_t v) {
  Timer1Regs next = now();
  const bool was_running = next.prescaler() != 0;
  next.write(r, v);
  if (r == T1Reg::tccr1b && was_running && next.prescaler() == 0) restarts_.push_back(t);
  h_.emplace_back(t, next);
}

const Timer1Regs& Timer1History::at(Tick t) const {
  const Timer1Regs* r = &reset_;
  for (auto& [when, regs] : h_) {
    if (when > t) break;
    r = &regs;
  }
  return *r;
}

bool Timer1History::restarted_within(Tick a, Tick b) const {
  for (Tick t : restarts_)
    if (t > a && t <= b) return true;
  return false;
}

void Timer1History::forget_before(Tick t) {
  while (h_.size() >= 2 && h_[1].first <= t) {
    reset_ = h_.front().second;
    h_.pop_front();
  }
  while (!restarts_.empty() && restarts_.front() < t) restarts_.pop_front();
}

}  // namespace servoscope
