// The firmware ELF's .mmcu section (simavr's avr_mcu_section.h records), on
// ELFs laid out byte by byte here as avr-gcc lays them out — the simavr
// firmware tests (tests/firmware/simavr_styles.sh) read real ones.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/read/firmware_elf.hpp"

using namespace servoscope;

namespace {

void put(std::string& b, std::size_t at, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>(v >> (8 * i) & 0xff);
}

std::string record(int tag, const std::string& payload) {
  return std::string(1, static_cast<char>(tag)) + static_cast<char>(payload.size()) + payload;
}

std::string fixed(const std::string& s, std::size_t n) { return s + std::string(n - s.size(), '\0'); }

// An ELF32 LE with three sections: null, .shstrtab, .mmcu holding `mmcu`.
std::string elf_with(const std::string& mmcu) {
  const std::string names = std::string("\0.shstrtab\0.mmcu\0", 17);
  std::string b(52, '\0');
  b[0] = 0x7f, b[1] = 'E', b[2] = 'L', b[3] = 'F', b[4] = 1, b[5] = 1, b[6] = 1;
  const std::size_t names_at = b.size();
  b += names;
  const std::size_t mmcu_at = b.size();
  b += mmcu;
  const std::size_t shoff = b.size();
  b += std::string(3 * 40, '\0');
  put(b, 0x20, static_cast<std::uint32_t>(shoff), 4);
  put(b, 0x2e, 40, 2);
  put(b, 0x30, 3, 2);
  put(b, 0x32, 1, 2);
  auto section = [&](int i, std::uint32_t name, std::size_t at, std::size_t size) {
    const std::size_t h = shoff + static_cast<std::size_t>(i) * 40;
    put(b, h, name, 4);
    put(b, h + 16, static_cast<std::uint32_t>(at), 4);
    put(b, h + 20, static_cast<std::uint32_t>(size), 4);
  };
  section(1, 1, names_at, names.size());
  section(2, 11, mmcu_at, mmcu.size());
  return b;
}

// What AVR_MCU(8000000, "atmega8"), a register trace and a port pin give,
// with the two zero bytes of padding GCC puts before the FREQUENCY record.
std::string atmega8_mmcu() {
  return record(15, std::string("B\x01\x00", 3) + fixed("OC1A", 32)) + record(14, std::string("\0\x88\x00", 3) + fixed("OCR1AL", 32)) +
         record(12, fixed("servo.vcd", 64)) + std::string(2, '\0') + record(2, std::string("\x00\x12\x7a\x00", 4)) +
         record(1, fixed("atmega8", 64)) + std::string("\0\0", 2);
}

}  // namespace

TEST(FirmwareElf, ReadsTheMcuTheClockAndTheTraces) {
  const FirmwareInfo f = parse_firmware_elf(elf_with(atmega8_mmcu()), "fw.elf");
  EXPECT_EQ(f.mcu, "atmega8");
  EXPECT_EQ(f.f_cpu, 8000000u);
  ASSERT_EQ(f.pins.size(), 1u);
  EXPECT_EQ(f.pins[0].port, 'B');
  EXPECT_EQ(f.pins[0].pin, 1);
  EXPECT_EQ(f.pins[0].name, "OC1A");
  ASSERT_EQ(f.registers.size(), 1u);
  EXPECT_EQ(f.registers[0], "OCR1AL");
}

TEST(FirmwareElf, KnowsWhichPortPinIsOC1AOrOC1B) {
  FirmwareInfo f;
  f.pins = {{'B', 1, "servo"}, {'B', 5, "PB5"}, {'B', 2, "b"}};
  f.mcu = "atmega328p";
  EXPECT_EQ(f.compare_output("servo"), "OC1A");
  EXPECT_EQ(f.compare_output("b"), "OC1B");
  EXPECT_EQ(f.compare_output("PB5"), "");
  f.mcu = "atmega2560";  // OC1A is PB5 there
  EXPECT_EQ(f.compare_output("PB5"), "OC1A");
  EXPECT_EQ(f.compare_output("servo"), "");
  f.mcu = "atmega88";  // not the ATmega8's table by accident: the same pins all the same
  EXPECT_EQ(f.compare_output("servo"), "OC1A");
}

// The 8-bit timers' outputs, from the datasheets' pin-out tables: PB3 is
// the ATmega8's OC2 and the ATmega328P's OC2A; PD3, PD6, PD5 are OC2B,
// OC0A, OC0B there; the ATmega2560 puts OC2A on PB4 and OC0B on PG5.
TEST(FirmwareElf, KnowsTheEightBitTimersOutputs) {
  FirmwareInfo f;
  f.pins = {{'B', 3, "pb3"}, {'D', 3, "pd3"}, {'D', 6, "pd6"}, {'D', 5, "pd5"}, {'B', 4, "pb4"}, {'G', 5, "pg5"}};
  f.mcu = "atmega8";
  EXPECT_EQ(f.compare_output("pb3"), "OC2");
  EXPECT_EQ(f.compare_output("pd3"), "");
  f.mcu = "atmega328p";
  EXPECT_EQ(f.compare_output("pb3"), "OC2A");
  EXPECT_EQ(f.compare_output("pd3"), "OC2B");
  EXPECT_EQ(f.compare_output("pd6"), "OC0A");
  EXPECT_EQ(f.compare_output("pd5"), "OC0B");
  f.mcu = "atmega2560";
  EXPECT_EQ(f.compare_output("pb4"), "OC2A");
  EXPECT_EQ(f.compare_output("pg5"), "OC0B");
  EXPECT_EQ(f.compare_output("pb3"), "");
}

TEST(FirmwareElf, RefusesWhatIsNotAFirmwareWithSimavrMetadata) {
  auto error_of = [](const std::string& bytes) {
    try {
      parse_firmware_elf(bytes, "x.elf");
    } catch (const InputError& e) {
      return e.message();
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("hello").find("not an ELF file"), std::string::npos);
  std::string elf = elf_with(atmega8_mmcu());
  std::string no_mmcu = elf;
  no_mmcu[52 + 11] = 'x';  // the section is now ".xmcu"
  EXPECT_NE(error_of(no_mmcu).find("no .mmcu section"), std::string::npos);
  EXPECT_NE(error_of(elf.substr(0, elf.size() - 50)).find("section headers lie outside the file"), std::string::npos);
  std::string big = elf;
  big[4] = 2;  // ELF64
  EXPECT_NE(error_of(big).find("not a 32-bit little-endian ELF"), std::string::npos);
  EXPECT_NE(error_of(elf_with(record(1, fixed("atmega8", 64)).substr(0, 20))).find("runs past the end"), std::string::npos);
}
