// libFuzzer harness: the VCD reader (simavr and other dumps) through check.
#include "capture_harness.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::check_capture(fuzz::text(data, size), "vcd");
  return 0;
}
