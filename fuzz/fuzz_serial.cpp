// libFuzzer harness: the serial stage after a reader (whose own harnesses
// fuzz the files): level changes to UART bytes, with the bit time given and
// learnt; bytes to Protocol 1.0 packets; packets to goal positions and to
// the decode's text and JSON. The input is read twice: as run lengths of a
// line (0xFF: an unknown level), and as the bytes on a bus. A byte 0xFE is
// a jump of 2^40 … 2^61 ticks, and one input in eight has a bit time of
// 2^30 … 2^61 ticks: times near the latest a reader hands on (kMaxTick),
// where a csv input found the packet gap overflowing a Tick.
#include <cmath>
#include <cstdlib>
#include <vector>

#include "harness.hpp"
#include "servoscope/report/serial_report.hpp"
#include "servoscope/serial/dynamixel.hpp"
#include "servoscope/serial/uart.hpp"

namespace {

using namespace servoscope;

// the time after `t` by the input's byte `d`, or -1 past what a reader hands on
Tick step(Tick t, std::uint8_t d, std::uint8_t shift, Tick usual) {
  const Tick dt = d == 0xFE ? Tick{1} << (40 + shift % 22) : usual;
  return t > kMaxTick - dt ? -1 : t + dt;
}

struct Sink final : ByteSink, dxl::PacketSink {
  explicit Sink(dxl::ParserOptions o) : parser(*this, o) {}
  dxl::PacketParser parser;
  dxl::ServoModel model;
  std::vector<dxl::GoalWrite> goals;
  SerialCapture capture;
  void on_byte(const UartByte& b) override { parser.on_byte(b); }
  void on_packet(const dxl::Packet& p) override {
    // a whole packet holds what its LENGTH says; a cut one never more
    if (p.ok() && p.params.size() + 2 != p.length) std::abort();
    if (p.params.size() + 2 > std::max<std::size_t>(p.length, 2)) std::abort();
    model.apply(p, goals);
    (void)packet_line(capture, p, -1);
    (void)packet_json(capture, p, 3);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  dxl::ParserOptions o;
  o.gap = 10 * (1 + data[0] % 64);
  o.response_window = 500;
  const double given = (data[0] & 7) == 7 ? std::ldexp(1.0, 30 + data[0] % 32) : 4.0 + data[0] % 29;
  for (const double bit : {0.0, given}) {
    Sink s(o);
    UartDecoder d(bit, s);
    Tick t = 0;
    bool high = true;
    for (std::size_t i = 1; i < size; ++i) {
      if (data[i] == 0xFF) {
        d.level(t, {0, false}, static_cast<std::uint32_t>(i));
      } else {
        high = !high;
        d.level(t, {high ? 1u : 0u, true}, static_cast<std::uint32_t>(i));
      }
      if ((t = step(t, data[i], data[i - 1], 1 + data[i])) < 0) break;
    }
    if (t < 0) t = kMaxTick;
    d.finish(t);
    s.parser.finish();
    (void)decode_summary(s.capture);
  }
  Sink s(o);
  Tick t = 0;
  for (std::size_t i = 1; i < size; ++i) {
    UartByte b;
    b.start = t;
    b.end = t + 10;
    b.value = data[i];
    b.framing_error = (data[i - 1] & 0x81) == 0x81;
    b.line = static_cast<std::uint32_t>(i);
    s.on_byte(b);
    if ((t = step(t, i % 7 == 0 ? data[i] : 0, data[i - 1], 10 + (i % 7 == 0 ? data[i] : 0))) < 0) break;
  }
  s.parser.finish();
  return 0;
}
