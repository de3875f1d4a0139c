// A UART line's level changes to bytes: 8 data bits, no parity, one stop bit
// (8N1, what a Dynamixel bus uses), idle high, LSB first. Each bit is
// sampled at its centre, counted from the falling edge of the start bit, as
// a UART receiver does; the edges inside each byte also measure the bit
// time the transmitter really used, which is what a baud rule judges.
// Constant memory: a byte is handed on as soon as its stop bit is sampled.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_SERIAL
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <vector>

#include "servoscope/base/time.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {

struct UartByte {
  Tick start = 0;             // the start bit's falling edge
  Tick end = 0;               // the end of its stop bit (nominal)
  std::uint8_t value = 0;
  bool framing_error = false; // the stop bit sampled low
  std::uint32_t line = 0;     // source line of the start edge
  int lane = 0;               // which signal: 0 the (first) line, 1 a second one
};

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void on_byte(const UartByte& b) = 0;
  // A falling edge that was no start bit: the line was high again at the
  // start bit's centre (a glitch shorter than half a bit).
  virtual void on_glitch(Tick /*t*/, std::uint32_t /*line*/, int /*lane*/) {}
};

// How the edges of the bytes placed the bits: per byte, the edge furthest
// into the frame divided by its bit number is that byte's bit time.
struct BitTiming {
  std::uint64_t bytes = 0;   // bytes with at least one edge after the start
  double sum = 0, min = 0, max = 0;  // bit time in ticks
  double mean() const { return bytes ? sum / static_cast<double>(bytes) : 0; }
  void add(double bit);
};

class UartDecoder {
 public:
  // `bit_ticks` > 0: the bit time in ticks (from the baud); 0: measured from
  // the first edges (the shortest run, refined by the runs that are a few
  // bits long), which holds back at most kLearnEdges edges. A measured bit
  // longer than `longest_bit` ticks is no UART's (the serial stage gives
  // 300 bd's, the slowest --baud takes): the line then stays undecoded.
  UartDecoder(double bit_ticks, ByteSink& sink, int lane = 0, double longest_bit = kLongestBit);
  // The longest bit at any timescale: 10 bits after any instant, or 160 (the
  // packet gap), still fit a Tick (an hour a bit at 1 fs, 5 h at 1 ps).
  static constexpr double kLongestBit = static_cast<double>(kMaxTick) / 256;
  void level(Tick t, Value v, std::uint32_t line);
  void finish(Tick end);
  // Time has reached t on another signal: every bit centre before it is
  // sampled, so a byte is handed on before what happens at t.
  void advance(Tick t) {
    if (bit_ > 0 && held_.empty()) sample_until(t);
  }

  // A line that fell and stayed low to the capture's end: where it fell,
  // and the source line of that edge (after finish()).
  struct LowToEnd {
    Tick at = 0;
    std::uint32_t line = 0;
  };
  const std::optional<LowToEnd>& low_to_end() const { return low_to_end_; }

  double bit_ticks() const { return bit_; }      // 0 until known
  bool measured() const { return learn_; }        // the bit time came from the line
  const BitTiming& timing() const { return timing_; }
  std::uint64_t bytes() const { return bytes_; }

  static constexpr std::size_t kLearnEdges = 4096;

 private:
  struct Change {
    Tick t;
    Value v;
    std::uint32_t line;
  };
  void apply(Tick t, Value v, std::uint32_t line);
  void sample_until(Tick t);  // every bit centre before t, on the level in force
  void give_held_low();       // the held low frame, if any, as the byte it was sampled as
  void learn();

  double bit_ = 0;
  double longest_;  // the longest bit it learns
  ByteSink& sink_;
  int lane_;
  bool learn_ = false;
  std::vector<Change> held_;  // edges held back while the bit time is learnt
  // A frame low from its start bit through its stop bit, without an edge:
  // a byte of 0 with a low stop bit if the line rises again (given then),
  // or the line released for good if it does not (the bus powered down, or
  // the probe's channel dropping at the end: never a byte, nor a collision).
  std::optional<UartByte> held_low_;
  std::optional<LowToEnd> low_to_end_;

  enum class State : std::uint8_t { unknown, idle, frame, wait_high };
  State state_ = State::unknown;
  bool high_ = false;  // the level in force (when known)
  Tick start_ = 0;
  std::uint32_t start_line_ = 0;
  int next_bit_ = 0;   // the next bit centre to sample: 0 start, 1..8 data, 9 stop
  std::uint8_t value_ = 0;
  Tick last_edge_ = 0;  // the frame's last edge after the start (for the bit time), start_ when none
  BitTiming timing_;
  std::uint64_t bytes_ = 0;
};

}  // namespace servoscope
