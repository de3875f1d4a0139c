#include "servoscope/generate/waveform.hpp"

#include <stdexcept>

namespace servoscope {

namespace {
constexpr Femtos kUs = 1'000'000'000;
}

const std::vector<WaveFormat>& wave_formats() {
  // Default sample intervals: 10 µs is a TDS record at 2.5 ms/div (2500 points
  // over two frames); logic analysers sample at 1 MHz or faster.
  static const std::vector<WaveFormat> f{
      {"vcd", ".vcd", "Value Change Dump: the pin, and the state as an 8-bit vector with --state-signal", false, 0},
      {"tek-tds", ".csv", "Tektronix TDS1000/TDS2000 CSV (header in columns 1-3, CRLF)", true, 10 * kUs},
      {"tek-mdo", ".csv", "Tektronix MDO/MSO/DPO CSV (Model,… TIME,CH1)", true, 10 * kUs},
      {"rigol", ".csv", "Rigol DS1000Z CSV (X,CH1,Start,Increment)", true, 10 * kUs},
      {"siglent", ".csv", "Siglent SDS1000X-E CSV from EasyScope", true, 10 * kUs},
      {"keysight", ".csv", "Keysight/Agilent InfiniiVision CSV (x-axis,1; engineering exponents)", true, 10 * kUs},
      {"picoscope", ".csv", "PicoScope 6 CSV (Time,Channel A / (ms),(V))", true, 10 * kUs},
      {"generic", ".csv", "time,servo CSV in seconds and volts", true, 10 * kUs},
      {"ltspice", ".txt", "LTspice text export (tab separated)", true, 10 * kUs},
      {"saleae", ".csv", "Saleae Logic 2 digital CSV (a row per change)", false, 1 * kUs},
      {"sigrok", ".csv", "sigrok-cli CSV (a row per sample, Samplerate in the header)", false, 1 * kUs},
      {"dsview", ".csv", "DSView CSV (a row per change)", false, 1 * kUs},
      {"timer-trace", ".txt", "ATmega Timer1 register writes for --clock-hz and --prescaler (docs/timer-trace.md)", false, 0},
  };
  return f;
}

const WaveFormat* find_wave_format(std::string_view name) {
  for (const auto& f : wave_formats())
    if (f.name == name) return &f;
  return nullptr;
}

std::unique_ptr<WaveWriter> make_wave_writer(std::string_view format) {
  const WaveFormat* f = find_wave_format(format);
  if (!f) throw std::invalid_argument("unknown waveform format: " + std::string(format));
  if (format == "vcd") return make_vcd_wave_writer();
  if (format == "timer-trace") return make_timer_trace_writer();
  if (f->analog) return make_scope_csv_writer(format);
  return make_logic_csv_writer(format);
}

}  // namespace servoscope
