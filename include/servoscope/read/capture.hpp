// What every reader delivers, whatever the format: a header naming the
// signals and the timescale, then time-ordered value changes of the probes
// the consumer asked for. One reader per format implements Reader; input
// arrives in chunks of any size and the reader keeps only an unparsed tail.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/base/time.hpp"

namespace servoscope {

// One declared variable. Declarations that share an identifier code (the
// same net seen from several scopes) share a `signal` number.
struct VarInfo {
  std::string id;            // identifier code in the file
  std::string type;          // wire, reg, integer, real, ...
  std::string name;          // reference name as declared, without range
  std::string path;          // scopes and name joined by dots: "tb.dut.clk"
  std::uint32_t width = 1;
  int msb = -1, lsb = -1;    // declared range, -1 when none
  bool is_real = false;
  std::uint32_t signal = 0;  // distinct identifier index
  std::uint32_t line = 0;    // where it is declared
  // The instrument's own number for the channel, -1 when it has none:
  // Saleae's "Channel 3" is 3 (Saleae counts from 0), a scope's CH2 or
  // Keysight's column "2" is 2. `--signal 3` means this number.
  int number = -1;
};

struct CaptureHeader {
  std::string format;        // "vcd", ...
  Timescale timescale;
  std::vector<VarInfo> vars; // in declaration order
  std::uint32_t signal_count = 0;
  bool first_is_default = false;  // channels (a CSV's): `--signal 2` may mean the second when none has a number
};

// Follow signal `signal`; `bit` is a bit position (0 = LSB), or -1 for the
// whole value.
struct Probe {
  std::uint32_t signal = 0;
  int bit = -1;
};

struct Value {
  std::uint64_t bits = 0;  // low 64 bits of the value; of a VCD `real`, the double's (std::bit_cast)
  bool known = false;      // false when any selected bit is x, z or similar
};

struct EdgeMetrics;  // analog_edges.hpp

// Where an analog channel's edges were taken: the state levels (histogram
// modes, or given), the reference and its hysteresis band, in volts.
struct AnalogLevels {
  double low = 0, high = 0, lower = 0, mid = 0, upper = 0;
  bool given = false;  // --levels, not the histogram
  // How clearly the amplitude histogram falls into two modes: Otsu's
  // separability η (between-class over total variance; 1 for a clean square
  // wave, about 0.81 for a sine, 0.75 for a triangle, 0.64 for noise).
  double separability = 1;
  bool bimodal = true;           // η ≥ kBimodal: the levels are sound
  std::uint64_t surveyed = 0;    // samples the histogram was built from
  bool late = false;             // not from the first window: two modes appeared only later
};
inline constexpr double kBimodal = 0.9;

// Sees what AnalogEdges decided and the samples it decided it from, within a
// window of ticks: what a zoom plot draws.
class AnalogTap {
 public:
  virtual ~AnalogTap() = default;
  virtual void levels(double low, double high, double lower, double mid, double upper) = 0;
  virtual void sample(Tick t, double v) = 0;   // every sample in the window
  virtual void crossing(Tick t, int level) = 0;  // every edge in the window (before the glitch filter)
};

// The window of ticks an AnalogTap sees; no tap: nothing is shown.
struct TapWindow {
  AnalogTap* tap = nullptr;
  Tick from = 0, to = -1;
};

class CaptureSink {
 public:
  virtual ~CaptureSink() = default;
  // Called once when the header is complete; returns the probes to follow.
  // An empty list means the body is not wanted (the reader then stops).
  virtual std::vector<Probe> on_header(const CaptureHeader& header) = 0;
  // Probe `probe` (index into the returned list) was given value `v` at `t`
  // (a value may be re-stated unchanged, e.g. by $dumpall).
  virtual void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) = 0;
  // The capture's first instant, once known (before any value at or after it).
  virtual void on_start(Tick start) = 0;
  // How finely the capture resolves time (a scope's sample interval), when
  // it is coarser than the tick; and the transition of each analog edge.
  virtual void on_resolution(Femtos) {}
  virtual void on_edge_metrics(std::size_t /*probe*/, const EdgeMetrics&) {}
  // An analog channel's state levels and reference band, once decided (volts).
  virtual void on_levels(std::size_t /*probe*/, const AnalogLevels&) {}
  // Evidence the reader itself finds unsound: `figure` ("time", …), why, where.
  virtual void on_doubt(std::string_view /*figure*/, const std::string& /*reason*/, std::uint32_t /*line*/) {}
  // Whether the sink wants to see the samples and decisions of an analog
  // probe (what a zoom plot draws): asked once per probe, after on_header.
  virtual TapWindow analog_tap(std::size_t /*probe*/) { return {}; }
  // End of input: the first and last time stamps the capture holds.
  virtual void on_end(Tick start, Tick end) = 0;
};

class Splittable;  // pieces.hpp

class Reader {
 public:
  virtual ~Reader() = default;
  // A reader whose body several threads may read in pieces; most cannot.
  virtual Splittable* splittable() { return nullptr; }
  virtual void feed(std::string_view chunk) = 0;  // any size, even one byte
  virtual void finish() = 0;                      // end of input
  virtual bool done() const { return false; }     // nothing more is wanted
};

}  // namespace servoscope
