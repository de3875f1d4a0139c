// Internal to the pipeline: the timer registers a VCD traces, found by the
// names simavr gives them (OCR1AL, ICR1H, TCCR1B, OCR2A, TCCR2…;
// timer_register), for the compare output being judged. Only a capture that
// traces the output's control and compare registers (CompareOutput::needed)
// can rebuild the pin; with any missing, it gives none and says which.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "servoscope/avr/timer.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {

struct TimerSignals {
  std::vector<std::pair<std::uint32_t, TimerReg>> regs;  // (signal, register), each signal once
  std::vector<std::string> missing;                       // needed registers the capture does not trace
  bool traced(TimerReg r) const {
    return std::any_of(regs.begin(), regs.end(), [&](auto& x) { return x.second == r; });
  }
};

inline TimerSignals timer_signals(const CaptureHeader& h, CompareOutput pin) {
  TimerSignals s;
  for (auto& v : h.vars)
    if (auto reg = timer_register(v.name); reg && reg->timer == pin.timer && reg->layout == pin.layout &&
                                           v.width == 8 && !v.is_real &&
                                           std::none_of(s.regs.begin(), s.regs.end(), [&](auto& x) { return x.first == v.signal; }))
      s.regs.emplace_back(v.signal, reg->reg);
  for (TimerReg r : pin.needed())
    if (!s.traced(r)) s.missing.push_back(register_name(pin.timer, pin.layout, r));
  if (!s.missing.empty()) s.regs.clear();
  return s;
}

// Whether the capture traces any timer register at all (then the register
// rule has something to say, if only why it does not judge the pin).
inline bool traces_timer_registers(const CaptureHeader& h) {
  return std::any_of(h.vars.begin(), h.vars.end(), [](auto& v) { return timer_register(v.name).has_value(); });
}

}  // namespace servoscope
