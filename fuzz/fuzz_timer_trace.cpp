// libFuzzer harness: firmware timer-register traces, the pin rebuilt through
// the Timer1 model, through check.
#include "capture_harness.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::check_capture(fuzz::text(data, size), "timer-trace");
  return 0;
}
