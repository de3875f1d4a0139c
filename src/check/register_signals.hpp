// Internal to the pipeline: the Timer1 registers a VCD traces, found by the
// names simavr gives them (OCR1AL, ICR1H, TCCR1B…; timer1_register). Only a
// capture that traces at least OCR1AL and TCCR1B can rebuild the pin, so
// any fewer give none.
#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "servoscope/avr/timer1.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {

// (signal, register) for each 8-bit Timer1 register of the capture, each
// signal once.
inline std::vector<std::pair<std::uint32_t, T1Reg>> timer1_register_signals(const CaptureHeader& h) {
  std::vector<std::pair<std::uint32_t, T1Reg>> out;
  for (auto& v : h.vars)
    if (auto reg = timer1_register(v.name); reg && v.width == 8 && !v.is_real &&
        std::none_of(out.begin(), out.end(), [&](auto& x) { return x.first == v.signal; }))
      out.emplace_back(v.signal, *reg);
  auto traced = [&](T1Reg r) { return std::any_of(out.begin(), out.end(), [&](auto& x) { return x.second == r; }); };
  if (!traced(T1Reg::ocr1al) || !traced(T1Reg::tccr1b)) out.clear();
  return out;
}

}  // namespace servoscope
