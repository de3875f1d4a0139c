#include "servoscope/read/firmware_elf.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>

#include "servoscope/base/diagnostic.hpp"

namespace servoscope {
namespace {

constexpr std::size_t kMaxElf = 64u << 20;

std::uint32_t le(std::string_view b, std::size_t at, int n) {
  std::uint32_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

std::string cstring(std::string_view b) { return std::string(b.substr(0, std::min(b.find('\0'), b.size()))); }

// The compare outputs of the MCUs whose timers servoscope models, by port
// pin (pin-out tables of the datasheets): the ATmega48/88/168/328 put OC1A
// on PB1, OC1B on PB2, OC2A on PB3, OC2B on PD3, OC0A on PD6, OC0B on PD5;
// the ATmega8 OC1A, OC1B and OC2 on PB1, PB2, PB3; the ATmega640/1280/2560
// OC1A, OC1B on PB5, PB6, OC0A on PB7, OC0B on PG5, OC2A on PB4, OC2B on PH6.
struct PinMap {
  const char* mcu_prefix;
  char port;
  int pin;
  const char* output;
};
#define SERVOSCOPE_MEGA_X8(m)                                                                          \
  {m, 'B', 1, "OC1A"}, {m, 'B', 2, "OC1B"}, {m, 'B', 3, "OC2A"}, {m, 'D', 3, "OC2B"}, {m, 'D', 6, "OC0A"}, \
      {m, 'D', 5, "OC0B"}
#define SERVOSCOPE_MEGA_XX0(m)                                                                         \
  {m, 'B', 5, "OC1A"}, {m, 'B', 6, "OC1B"}, {m, 'B', 7, "OC0A"}, {m, 'G', 5, "OC0B"}, {m, 'B', 4, "OC2A"}, \
      {m, 'H', 6, "OC2B"}
constexpr PinMap kPins[] = {
    SERVOSCOPE_MEGA_X8("atmega48"),   SERVOSCOPE_MEGA_X8("atmega88"),    SERVOSCOPE_MEGA_X8("atmega168"),
    SERVOSCOPE_MEGA_X8("atmega328"),  SERVOSCOPE_MEGA_XX0("atmega640"),  SERVOSCOPE_MEGA_XX0("atmega1280"),
    SERVOSCOPE_MEGA_XX0("atmega2560"), {"atmega8", 'B', 1, "OC1A"},       {"atmega8", 'B', 2, "OC1B"},
    {"atmega8", 'B', 3, "OC2"},
};
#undef SERVOSCOPE_MEGA_X8
#undef SERVOSCOPE_MEGA_XX0

}  // namespace

std::string FirmwareInfo::compare_output(std::string_view trace_name) const {
  for (const auto& p : pins) {
    if (p.name != trace_name) continue;
    for (const auto& m : kPins) {
      const std::string_view prefix = m.mcu_prefix;
      // "atmega8" must not match "atmega88": the prefix is followed by a letter or nothing
      const bool same = mcu.rfind(prefix, 0) == 0 &&
                        (mcu.size() == prefix.size() || std::isalpha(static_cast<unsigned char>(mcu[prefix.size()])));
      if (same && p.port == m.port && p.pin == m.pin) return m.output;
    }
  }
  return {};
}

FirmwareInfo parse_firmware_elf(std::string_view b, const std::string& file) {
  auto fail = [&](const std::string& why) -> FirmwareInfo { throw InputError({file, 0, 0}, why); };
  if (b.size() < 52 || b.substr(0, 4) != "\x7f" "ELF") return fail("not an ELF file (an AVR firmware .elf)");
  if (b[4] != 1 || b[5] != 1) return fail("not a 32-bit little-endian ELF: not an AVR firmware");
  const std::uint32_t shoff = le(b, 0x20, 4);
  const std::uint32_t shentsize = le(b, 0x2e, 2), shnum = le(b, 0x30, 2), shstrndx = le(b, 0x32, 2);
  if (shentsize < 40 || shnum == 0 || shstrndx >= shnum || shoff > b.size() ||
      (b.size() - shoff) / shentsize < shnum)
    return fail("the ELF's section headers lie outside the file (truncated?)");
  auto section = [&](std::uint32_t i, std::uint32_t& offset, std::uint32_t& size) {
    const std::size_t h = shoff + std::size_t{i} * shentsize;
    offset = le(b, h + 16, 4);
    size = le(b, h + 20, 4);
    if (offset > b.size() || size > b.size() - offset) fail(fmt::format("section {} of the ELF lies outside the file", i));
    return le(b, h, 4);  // its name's offset in the section-name table
  };
  std::uint32_t names_at = 0, names_size = 0;
  section(shstrndx, names_at, names_size);
  const std::string_view names = b.substr(names_at, names_size);
  std::string_view mmcu;
  for (std::uint32_t i = 0; i < shnum; ++i) {
    std::uint32_t at = 0, size = 0;
    const std::uint32_t name = section(i, at, size);
    if (name < names.size() && cstring(names.substr(name)) == ".mmcu") mmcu = b.substr(at, size);
  }
  if (mmcu.data() == nullptr)
    return fail("the ELF has no .mmcu section: build the firmware with simavr's AVR_MCU(F_CPU, \"mcu\") "
                "(avr_mcu_section.h) so that the clock is recorded");
  FirmwareInfo info;
  info.file = file;
  for (std::size_t p = 0; p + 2 <= mmcu.size();) {
    const unsigned tag = static_cast<unsigned char>(mmcu[p]), len = static_cast<unsigned char>(mmcu[p + 1]);
    if (p + 2 + len > mmcu.size()) return fail(".mmcu: a record runs past the end of the section");
    const std::string_view v = mmcu.substr(p + 2, len);
    if (tag == 1) info.mcu = cstring(v);
    if (tag == 2 && len >= 4) info.f_cpu = le(v, 0, 4);
    // tag 0 is the AVR_MCU marker, and the zeros GCC pads between records
    // read as empty records of tag 0: both are skipped, as simavr does
    if (tag == 14 && len >= 3) info.registers.push_back(cstring(v.substr(3)));
    if (tag == 15 && len >= 3) info.pins.push_back({v[0], static_cast<int>(le(v, 1, 2)), cstring(v.substr(3))});
    p += 2 + len;
  }
  return info;
}

FirmwareInfo read_firmware_elf(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file, 0, 0}, fmt::format("cannot read the firmware: {}", std::strerror(errno)));
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size > static_cast<std::streamoff>(kMaxElf)) throw InputError({file, 0, 0}, "a firmware ELF larger than 64 MiB");
  in.seekg(0);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  return parse_firmware_elf(bytes, file);
}

}  // namespace servoscope
