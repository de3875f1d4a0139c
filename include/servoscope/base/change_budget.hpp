// A pin model's budget of level changes (the AVR's TimerPin, the RP2040's
// PwmPin). Registers that toggle a pin every few cycles over a long trace
// would otherwise be rebuilt for hours (4 Mi changes took seconds under the
// sanitizers), while a servo's month-long soak needs hundreds of millions.
// So the first kFree changes are free; past them the pin may change once
// per `cycles_per_change` cycles since cycle 0 (a 50 Hz servo changes it
// once per 10 ms), up to ceiling() in all (2^29: 62 days of 50 Hz).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <string>
#include <string_view>

namespace servoscope {

class ChangeBudget {
 public:
  static constexpr std::uint64_t kFree = 1u << 20;
  explicit constexpr ChangeBudget(std::uint64_t cycles_per_change) : per_(cycles_per_change) {}

  // One more change at `cycle`: counted and true within the budget; else
  // false, and the budget is spent from `cycle` on (the model stops).
  bool spend(std::uint64_t cycle) {
    if (changes_ >= ceiling_ || (changes_ >= kFree && changes_ - kFree >= cycle / per_)) {
      exhausted_ = true;
      exhausted_at_ = cycle;
      return false;
    }
    ++changes_;
    return true;
  }
  std::uint64_t changes() const { return changes_; }
  std::uint64_t cycles_per_change() const { return per_; }
  bool exhausted() const { return exhausted_; }
  std::uint64_t exhausted_at() const { return exhausted_at_; }
  // … at the ceiling of changes in all, not by changing too often
  bool at_ceiling() const { return changes_ >= ceiling_; }

  // Why a trace whose budget ran out is refused: `pin` as the message names
  // it ("the pin", "PWM2A"), `clock_hz` to put the cycle in seconds.
  std::string refusal(std::string_view pin, std::uint64_t clock_hz) const;

  static std::uint64_t ceiling() { return ceiling_; }
  // A lower ceiling for every pin model, for the fuzz harnesses only: their
  // 2 s time-out is for hangs, and a month of servo frames is work, not a hang.
  static void limit(std::uint64_t most) { ceiling_ = most; }

 private:
  std::uint64_t per_;
  std::uint64_t changes_ = 0;
  bool exhausted_ = false;
  std::uint64_t exhausted_at_ = 0;
  static inline std::uint64_t ceiling_ = std::uint64_t{1} << 29;
};

}  // namespace servoscope
