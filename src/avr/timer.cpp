#include "servoscope/avr/timer.hpp"

#include "servoscope/base/text.hpp"

namespace servoscope {

std::optional<TimerRegister> timer_register(std::string_view n) {
  using L = TimerLayout;
  using R = TimerReg;
  struct Name {
    const char* name;
    TimerRegister reg;
  };
  static constexpr Name kNames[] = {
      {"TCCR1A", {1, L::t16, R::ctrl_a}}, {"TCCR1B", {1, L::t16, R::ctrl_b}}, {"OCR1AL", {1, L::t16, R::ocr_a_l}},
      {"OCR1AH", {1, L::t16, R::ocr_a_h}}, {"OCR1BL", {1, L::t16, R::ocr_b_l}}, {"OCR1BH", {1, L::t16, R::ocr_b_h}},
      {"ICR1L", {1, L::t16, R::icr_l}},    {"ICR1H", {1, L::t16, R::icr_h}},    {"TCCR0A", {0, L::t8, R::ctrl_a}},
      {"TCCR0B", {0, L::t8, R::ctrl_b}},   {"OCR0A", {0, L::t8, R::ocr_a_l}},   {"OCR0B", {0, L::t8, R::ocr_b_l}},
      {"TCCR2A", {2, L::t8, R::ctrl_a}},   {"TCCR2B", {2, L::t8, R::ctrl_b}},   {"OCR2A", {2, L::t8, R::ocr_a_l}},
      {"OCR2B", {2, L::t8, R::ocr_b_l}},   {"TCCR2", {2, L::t8_single, R::ctrl_a}}, {"OCR2", {2, L::t8_single, R::ocr_a_l}},
  };
  for (const Name& x : kNames)
    if (n == x.name) return x.reg;
  return std::nullopt;
}

std::string register_name(int timer, TimerLayout layout, TimerReg reg) {
  const std::string n = std::to_string(timer);
  if (layout == TimerLayout::t8_single) return reg == TimerReg::ctrl_a ? "TCCR" + n : "OCR" + n;
  const bool wide = layout == TimerLayout::t16;
  switch (reg) {
    case TimerReg::ctrl_a: return "TCCR" + n + "A";
    case TimerReg::ctrl_b: return "TCCR" + n + "B";
    case TimerReg::ocr_a_l: return "OCR" + n + (wide ? "AL" : "A");
    case TimerReg::ocr_a_h: return "OCR" + n + "AH";
    case TimerReg::ocr_b_l: return "OCR" + n + (wide ? "BL" : "B");
    case TimerReg::ocr_b_h: return "OCR" + n + "BH";
    case TimerReg::icr_l: return "ICR" + n + "L";
    case TimerReg::icr_h: return "ICR" + n + "H";
  }
  return {};
}

std::string CompareOutput::name() const {
  std::string s = "OC" + std::to_string(timer);
  if (layout != TimerLayout::t8_single) s += unit == 0 ? 'A' : 'B';
  return s;
}

std::vector<TimerReg> CompareOutput::needed() const {
  using R = TimerReg;
  if (layout == TimerLayout::t8_single) return {R::ctrl_a, R::ocr_a_l};
  std::vector<R> v{R::ctrl_a, R::ctrl_b, unit == 0 ? R::ocr_a_l : R::ocr_b_l};
  if (layout == TimerLayout::t16) v.push_back(unit == 0 ? R::ocr_a_h : R::ocr_b_h);
  return v;
}

std::optional<CompareOutput> compare_output(std::string_view p) {
  for (int t : {0, 1, 2}) {
    const TimerLayout l = t == 1 ? TimerLayout::t16 : TimerLayout::t8;
    for (int u : {0, 1})
      if (iequals(p, CompareOutput{t, u, l}.name())) return CompareOutput{t, u, l};
  }
  if (iequals(p, "OC2")) return CompareOutput{2, 0, TimerLayout::t8_single};
  return std::nullopt;
}

int TimerRegs::wgm() const {
  switch (layout) {
    case TimerLayout::t16: return ((ctrl_b >> 3) & 3) << 2 | (ctrl_a & 3);
    case TimerLayout::t8: return ((ctrl_b >> 3) & 1) << 2 | (ctrl_a & 3);
    case TimerLayout::t8_single: return ((ctrl_a >> 3) & 1) << 1 | ((ctrl_a >> 6) & 1);  // WGM21, WGM20
  }
  return 0;
}

TimerMode TimerRegs::mode() const {
  using W = Waveform;
  using T = TopFrom;
  const int m = wgm();
  if (layout == TimerLayout::t16) {
    // table 16-4 of the ATmega328P datasheet
    static constexpr TimerMode k16[16] = {
        {W::normal, T::fixed, 0xffff}, {W::phase, T::fixed, 0xff},     {W::phase, T::fixed, 0x1ff},
        {W::phase, T::fixed, 0x3ff},   {W::ctc, T::ocra, 0},           {W::fast, T::fixed, 0xff},
        {W::fast, T::fixed, 0x1ff},    {W::fast, T::fixed, 0x3ff},     {W::phase_freq, T::icr, 0},
        {W::phase_freq, T::ocra, 0},   {W::phase, T::icr, 0},          {W::phase, T::ocra, 0},
        {W::ctc, T::icr, 0},           {W::reserved, T::fixed, 0xffff}, {W::fast, T::icr, 0},
        {W::fast, T::ocra, 0},
    };
    return k16[m];
  }
  // tables 15-8 and 18-8 (Timer0, Timer2), and the ATmega8's table 50
  static constexpr TimerMode k8[8] = {
      {W::normal, T::fixed, 0xff},   {W::phase, T::fixed, 0xff}, {W::ctc, T::ocra, 0},
      {W::fast, T::fixed, 0xff},     {W::reserved, T::fixed, 0xff}, {W::phase, T::ocra, 0},
      {W::reserved, T::fixed, 0xff}, {W::fast, T::ocra, 0},
  };
  return k8[m];
}

int TimerRegs::com(int unit) const {
  if (layout == TimerLayout::t8_single) return unit == 0 ? (ctrl_a >> 4) & 3 : 0;
  return (ctrl_a >> (unit == 0 ? 6 : 4)) & 3;
}

bool TimerRegs::toggles(int unit) const {
  if (unit != 0) return false;
  const int m = wgm();
  if (layout == TimerLayout::t16) return m >= 8 && m <= 11 ? true : m == 14 || m == 15;
  if (layout == TimerLayout::t8) return m == 5 || m == 7;  // WGMn2 set
  return false;
}

bool TimerRegs::drives(int unit) const {
  const int c = com(unit);
  const TimerMode m = mode();
  if (c == 0 || m.wave == Waveform::reserved) return false;
  return c != 1 || !m.pwm() || toggles(unit);
}

int TimerRegs::prescaler() const {
  const int cs = (layout == TimerLayout::t8_single ? ctrl_a : ctrl_b) & 7;
  // Timer2 has its own prescaler, with 32 and 128 and no external clock
  static constexpr int kTimer2[8] = {0, 1, 8, 32, 64, 128, 256, 1024};
  static constexpr int kOthers[8] = {0, 1, 8, 64, 256, 1024, 0, 0};  // 6, 7: an external clock
  return timer == 2 ? kTimer2[cs] : kOthers[cs];
}

void TimerRegs::write(TimerReg r, std::uint8_t v) {
  auto commit = [&](std::uint16_t& reg, std::uint8_t high_byte) { reg = static_cast<std::uint16_t>(high_byte << 8 | v); };
  switch (r) {
    case TimerReg::ctrl_a: ctrl_a = v; break;
    case TimerReg::ctrl_b: ctrl_b = v; break;
    // 16-bit registers: the high byte waits, the low byte's write commits both
    // (an 8-bit timer's high byte stays 0)
    case TimerReg::ocr_a_h: high[0] = v; break;
    case TimerReg::ocr_a_l: commit(ocr[0], high[0]); break;
    case TimerReg::ocr_b_h: high[1] = v; break;
    case TimerReg::ocr_b_l: commit(ocr[1], high[1]); break;
    case TimerReg::icr_h: high[2] = v; break;
    case TimerReg::icr_l: commit(icr, high[2]); break;
  }
}

}  // namespace servoscope
