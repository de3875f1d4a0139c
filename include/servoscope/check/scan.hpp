// What each channel of a capture holds, read in one pass: pulses, widths,
// periods, duty, and whether it looks like a servo signal — for the capture
// nobody labelled (`servoscope scan`) and for choosing the channel when the
// user names none (analysis.hpp).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <string>
#include <vector>

#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/measure/pulse.hpp"

namespace servoscope {

struct ChannelScan {
  std::string name;     // as --signal takes it
  std::string type;     // as the capture declares it: wire, logic, analog…
  DurationStats width, period;
  bool servo = false;   // looks like a servo signal (servo_like)
  std::string why;      // what it looks like, in a few words
  double serial_baud = 0;  // its shortest high run is one bit of this common baud: a serial line? (0: no)
};

struct ScanResult {
  std::string file, format;
  Timescale timescale;
  Tick start = 0, end = 0;
  std::vector<ChannelScan> channels;  // the capture's 1-bit signals, in declaration order
};

// At most this many channels are scanned (a VCD of a whole design has
// thousands of 1-bit nets): the others are named, not measured.
inline constexpr std::size_t kMaxScanned = 256;

// Reads `file` once, following every 1-bit signal (`options` gives the
// format, the polarity and the analog edges; its signal is ignored). A servo
// signal is three pulses at least whose widths all lie within the spec's
// pulse range (with its tolerance) and whose mean period lies within its
// period range; without a spec, widths of 0.5–2.5 ms every 10–30 ms.
ScanResult scan_capture(const std::string& file, const AnalysisOptions& options);
bool servo_like(const ChannelScan& c, Timescale ts, const Spec* spec);

// The common baud (1 Mbd down to 9600 bd) of which `shortest_s` is one bit,
// within 5 %, when the longest high run (an idle stretch) is more than eight
// times it and the line is high at least half the time (`duty`: mean width
// over mean period; a UART idles high): the high runs of a serial line, not
// a pulse train. Else 0. A PWM with one short pulse has the first two (a
// LIDAR-Lite's 18 µs against 669 ms, 57 600 bd's bit within 4 %), not the third.
double serial_line_baud(double shortest_s, double longest_s, double duty);

}  // namespace servoscope
