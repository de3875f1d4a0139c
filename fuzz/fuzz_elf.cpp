// libFuzzer harness: the firmware ELF that `check --elf` reads (its section
// headers and simavr's .mmcu records), and the pin lookup it feeds.
#include "harness.hpp"
#include "servoscope/read/firmware_elf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::accept_input_errors([&] {
    const servoscope::FirmwareInfo f = servoscope::parse_firmware_elf(fuzz::text(data, size), "fuzz.elf");
    for (const auto& p : f.pins) f.compare_output(p.name);
  });
  return 0;
}
