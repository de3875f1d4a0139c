// What an AVR firmware ELF says about the run it made, from its `.mmcu`
// section: simavr's metadata (avr_mcu_section.h, `AVR_MCU(F_CPU, "atmega328p")`
// and the VCD trace declarations). The section is a list of records — a tag
// byte, a length byte, that many bytes — with zero padding between some of
// them (read as empty records of tag 0, as simavr reads them); servoscope reads
// NAME (1: the MCU, 64 bytes), FREQUENCY (2: F_CPU, 32-bit little-endian),
// VCD_TRACE (14: a register's address and trace name) and VCD_PORTPIN
// (15: a port letter, a pin number and the trace name), and skips the rest.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace servoscope {

struct FirmwareInfo {
  std::string file;
  std::string mcu;            // "atmega328p"; empty when the ELF does not say
  std::uint32_t f_cpu = 0;    // Hz; 0 when the ELF does not say
  struct PortPin {
    char port = 0;            // 'B'
    int pin = 0;              // 1
    std::string name;         // the trace's name in the VCD: "OC1A", "PB5"
  };
  std::vector<PortPin> pins;
  std::vector<std::string> registers;  // names of the register traces

  // The timer compare output a traced pin is on this MCU ("OC1A"), or "".
  std::string compare_output(std::string_view trace_name) const;
};

// Reads `file`; throws InputError when it is not a 32-bit little-endian ELF
// or has no `.mmcu` section (it was not built for simavr's metadata).
FirmwareInfo read_firmware_elf(const std::string& file);
// The same from the file's bytes (at most 64 MiB).
FirmwareInfo parse_firmware_elf(std::string_view bytes, const std::string& file);

}  // namespace servoscope
