#include "servoscope/formats.hpp"

#include <fmt/format.h>

#include "servoscope/vcd_reader.hpp"

namespace servoscope {

const std::vector<FormatInfo>& known_formats() {
  static const std::vector<FormatInfo> list{
      {"vcd", "Value Change Dump (IEEE 1364): simavr, sigrok, Icarus Verilog, GTKWave", ".vcd"},
  };
  return list;
}

std::string detect_format(const std::string& file, std::string_view head) {
  std::size_t i = 0;
  if (head.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte order mark
  while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '\r' || head[i] == '\n')) ++i;
  if (i == head.size()) throw InputError({file, 0, 0}, "empty file: nothing to read");
  if (head[i] == '$') return "vcd";
  throw InputError({file, 1, 1},
                   "not a capture servoscope can read (expected a VCD starting with a $keyword); "
                   "see `servoscope formats`");
}

std::unique_ptr<Reader> make_reader(std::string_view format, const std::string& file, CaptureSink& sink,
                                    Warnings& warnings) {
  if (format == "vcd") return make_vcd_reader(file, sink, warnings);
  throw InputError({file, 0, 0}, fmt::format("unknown format '{}'; see `servoscope formats`", format));
}

}  // namespace servoscope
