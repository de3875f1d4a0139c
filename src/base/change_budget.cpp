#include "servoscope/base/change_budget.hpp"

#include <fmt/format.h>

namespace servoscope {

std::string ChangeBudget::refusal(std::string_view pin, std::uint64_t clock_hz) const {
  const double s = static_cast<double>(exhausted_at_) / static_cast<double>(clock_hz);
  if (at_ceiling())
    // a 50 Hz servo changes its pin 100 times a second
    return fmt::format("the registers toggle {} more than {} times by cycle {} ({:.6f} s; {:.0f} days of a 50 Hz "
                       "servo): more than servoscope rebuilds",
                       pin, ceiling_, exhausted_at_, s, static_cast<double>(ceiling_) / 100 / 86400);
  return fmt::format("the registers toggle {} more than {} times, and more often than once per {} cycles, by cycle {} "
                     "({:.6f} s): no servo signal, and more than servoscope rebuilds",
                     pin, kFree, per_, exhausted_at_, s);
}

}  // namespace servoscope
