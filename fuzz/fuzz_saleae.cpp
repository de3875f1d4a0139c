// libFuzzer harness: Saleae Logic 2 binary exports (versions 0 and 1,
// digital and analog) through `check`, fed in the input's own chunk sizes
// as a pipe would deliver them.
#include "capture_harness.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::check_capture(fuzz::text(data, size), "saleae-binary");
  return 0;
}
