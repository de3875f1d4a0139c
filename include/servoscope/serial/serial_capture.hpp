// One capture of a Dynamixel bus, read end to end: the chosen line through
// the UART decoder (or a firmware's UDR0 register trace, byte by byte), the
// bytes to packets, the packets to goal positions, each with the
// Para-analyzer state in force when a state signal is given. Streams; the
// consumer sees every packet and goal in time order.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_SERIAL
#include "servoscope/base/stage.hpp"
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/base/time.hpp"
#include "servoscope/read/analog_edges.hpp"
#include "servoscope/read/byte_source.hpp"
#include "servoscope/serial/dynamixel.hpp"

namespace servoscope {

struct SerialOptions {
  std::string signal;        // the line, or an 8-bit register trace (simavr's UDR0); "" = the only 1-bit signal
  std::string format;        // "" = detect
  double baud = 0;           // 0 = measured from the line
  std::string rx;            // the servo's side on a line of its own ("" = one half-duplex line)
  std::string state_signal;  // a vector holding the Para-analyzer state (PORTD), "" = none
  Femtos gap = 0;            // longest pause inside a packet; 0 = 16 byte times
  Femtos response_window = 2'000'000'000'000;  // a status starts within this of its instruction: 2 ms
  AnalogOptions analog;
  ByteSource* source = nullptr;  // read from here, not from the file (which then only names it)
};

struct SerialCapture {
  std::string file, format, signal;
  std::string rx_signal;     // the servo's side, when on its own line
  Timescale timescale;
  Femtos resolution = 0;  // a logic analyser's sample interval (0: the tick)
  Tick start = 0, end = 0;
  // bytes from a register trace (what the firmware wrote, at the write):
  // no line, so no bit timing and no framing to judge
  bool register_trace = false;
  double baud = 0;            // the baud the bytes were sampled at
  bool baud_measured = false; // … measured from the line (no --baud or spec)
  BitTiming timing;           // the bit time the edges show, in ticks
  std::uint64_t bytes = 0, framing_errors = 0, glitches = 0, strays = 0, packets = 0;
  Warnings warnings;
  // what the reader found unsound (a scope record's levels, edges or time
  // column): "figure: reason"; a verdict resting on them is uncertain
  std::vector<std::string> doubts;
  // the finest time step worth printing: a tenth of a logic analyser's
  // sample interval, else a hundredth of a bit, never below the tick
  double shown_resolution() const {
    const double tick = timescale.tick_seconds();
    if (resolution > timescale.fs_per_tick) return seconds_from_femtos(resolution) / 10;
    return baud > 0 ? std::max(tick, 0.01 / baud) : tick;
  }
  double measured_baud() const {
    return timing.bytes ? 1.0 / timescale.seconds_f(timing.mean()) : 0;
  }
};

class SerialListener {
 public:
  virtual ~SerialListener() = default;
  virtual void on_start(const SerialCapture& /*capture*/) {}
  // state: the Para-analyzer state in force (-1: no state signal, 0: none yet)
  virtual void on_state(Tick /*t*/, int /*state*/) {}
  virtual void on_packet(const dxl::Packet& p, int state) = 0;
  virtual void on_goal(const dxl::GoalWrite& /*g*/, int /*state*/) {}
  // A status answering a READ of Present Position: where the servo says it is.
  virtual void on_present(const dxl::GoalWrite& /*where*/, int /*state*/) {}
  virtual void on_byte(const UartByte& /*b*/) {}   // every byte, before its packet
  virtual void on_glitch(Tick /*t*/, std::uint32_t /*line*/) {}
  virtual void on_stray(const UartByte& /*b*/) {}
};

// Throws InputError for a capture that cannot be read, or a signal that is
// neither a line nor a byte trace.
SerialCapture read_serial(const std::string& file, const SerialOptions& options, SerialListener& listener);

}  // namespace servoscope
