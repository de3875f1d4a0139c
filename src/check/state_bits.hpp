// Internal to the pipeline: the Para-analyzer state carried by the capture
// itself — one vector signal (PORTD), one bit, or a group of 1-bit signals
// given LSB first ("B0,B1,B2,B3") whose bits are put together here.
#pragma once
#include <cstdint>
#include <string_view>
#include <vector>

#include "servoscope/read/capture.hpp"

namespace servoscope {

class StateBits {
 public:
  explicit StateBits(std::size_t parts = 0) : bits_(parts) {}

  // "PORTD" → {"PORTD"}; "B0,B1,B2" → {"B0", "B1", "B2"} (LSB first).
  static std::vector<std::string_view> parts(std::string_view state_signal) {
    std::vector<std::string_view> out;
    for (auto comma = state_signal.find(',');; comma = state_signal.find(',')) {
      out.push_back(state_signal.substr(0, comma));
      if (comma == std::string_view::npos) break;
      state_signal.remove_prefix(comma + 1);
    }
    return out;
  }

  // Part `part` changed to `v`: the state now, 0 while any bit is unknown
  // (x: no decision yet).
  std::uint64_t set(std::size_t part, Value v) {
    bits_[part] = v;
    if (bits_.size() == 1) return v.known ? v.bits : 0;
    std::uint64_t state = 0;
    for (std::size_t i = 0; i < bits_.size(); ++i) {
      if (!bits_[i].known) return 0;
      state |= (bits_[i].bits & 1u) << i;
    }
    return state;
  }

 private:
  std::vector<Value> bits_;
};

}  // namespace servoscope
