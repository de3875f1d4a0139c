#include "servoscope/read/formats.hpp"
#include "servoscope/read/saleae_binary.hpp"
#include "servoscope/read/sigrok_session.hpp"

#include <fmt/format.h>

#include "servoscope/read/csv_reader.hpp"
#include "servoscope/read/timer_trace_reader.hpp"
#include "servoscope/read/vcd_reader.hpp"

namespace servoscope {

const std::vector<FormatInfo>& known_formats() {
  static const std::vector<FormatInfo> list{
      {"vcd", "Value Change Dump (IEEE 1364): simavr, sigrok, Icarus Verilog, GTKWave", ".vcd"},
      {"tek-tds", "Tektronix TDS1000/TDS2000/TBS1000 CSV (one or two channels)", ".csv"},
      {"tek-mdo", "Tektronix MDO/MSO/DPO/TBS1000C and 4/5/6 Series CSV", ".csv"},
      {"rigol", "Rigol DS1000Z (with or without Sequence), DS1000E, MSO5000 CSV", ".csv"},
      {"siglent", "Siglent SDS1000X-E CSV, from EasyScope or saved on the scope", ".csv"},
      {"keysight", "Keysight/Agilent InfiniiVision CSV and ASCII XY (x-axis,1,2)", ".csv"},
      {"picoscope", "PicoScope 6 CSV, units per column, also ';' with decimal commas", ".csv"},
      {"rohde-schwarz", "Rohde & Schwarz RTB/RTM/RTA/RTC and Hameg HMO CSV (in s,CH1 in V or [s],CH1[V])", ".csv"},
      {"digilent", "Digilent WaveForms oscilloscope and logic analyser export (#Digilent WaveForms …)", ".csv .txt"},
      {"saleae", "Saleae Logic 2 and Logic 1.x digital CSV (one row per change)", ".csv"},
      {"sigrok", "sigrok-cli CSV output (; comments, Samplerate, a row per sample)", ".csv"},
      {"dsview", "DSView CSV (; Sample rate, Time(s), change rows)", ".csv"},
      {"generic", "a header row naming the columns, time first (time, time_ms, Time (us)…)", ".csv"},
      {"ltspice", "LTspice waveform text export (tab separated)", ".txt"},
      {"timer-trace", "firmware Timer1 register writes (docs/timer-trace.md); the OC1A pin is reconstructed", ".txt"},
      {"sigrok-session", "sigrok session (PulseView, sigrok-cli -o): a zip of logic and analog channels", ".sr"},
      {"saleae-binary", "Saleae Logic 2 binary export, versions 0 and 1 (digital_N.bin, analog_N.bin)", ".bin"},
  };
  return list;
}

std::string detect_format(const std::string& file, std::string_view head) {
  std::size_t i = 0;
  if (head.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte order mark
  while (i < head.size() && (head[i] == ' ' || head[i] == '\t' || head[i] == '\r' || head[i] == '\n')) ++i;
  if (i == head.size()) throw InputError({file, 0, 0}, "empty file: nothing to read");
  if (is_zip(head)) return "sigrok-session";
  if (is_saleae_binary(head)) return "saleae-binary";
  if (head[i] == '$') return "vcd";
  if (looks_like_timer_trace(head.substr(i))) return "timer-trace";
  std::string csv = detect_csv_dialect(head);
  if (!csv.empty()) return csv;
  if (head.find('\0') != std::string_view::npos)
    throw InputError({file, 1, 1}, "a binary file, not a capture servoscope can read; see `servoscope formats`");
  throw InputError({file, 1, 1},
                   "not a capture servoscope can read (no VCD header, no CSV header it knows); see `servoscope formats`, "
                   "or name the dialect with --format");
}

std::unique_ptr<Reader> make_reader(std::string_view format, const std::string& file, CaptureSink& sink,
                                    Warnings& warnings, const AnalogOptions& analog) {
  if (format == "vcd") return make_vcd_reader(file, sink, warnings);
  if (format == "timer-trace") return make_timer_trace_reader(file, sink, warnings);
  if (format == "saleae-binary") return make_saleae_binary_reader(file, sink, warnings, analog);
  if (format == "sigrok-session")
    throw InputError({file, 0, 0}, "a sigrok session (.sr) is a zip archive, read from its file, not from standard input "
                                   "or a pipe: give its path, or convert it (sigrok-cli -i F.sr -O csv | servoscope …)");
  for (auto d : csv_dialects())
    if (format == d) return make_csv_reader(std::string(format), file, sink, warnings, analog);
  throw InputError({file, 0, 0}, fmt::format("unknown format '{}'; see `servoscope formats`", format));
}

}  // namespace servoscope
