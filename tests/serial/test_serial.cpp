// The serial stage: UART bytes from edges, Dynamixel Protocol 1.0 packets
// from bytes, and the whole path from a generated bus to the check's
// verdict. Truth from outside the decoder: the e-Manual's checksum example,
// bits laid out here by hand, and the generator's own packet list.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdio>
#include <set>
#include <sstream>

#include "servoscope/check/serial_check.hpp"
#include "servoscope/generate/dynamixel_line.hpp"
#include "servoscope/generate/waveform.hpp"
#include "servoscope/serial/dynamixel.hpp"
#include "servoscope/serial/serial_capture.hpp"
#include "servoscope/serial/uart.hpp"
#include "support.hpp"

namespace servoscope {
namespace {

using test::run_servoscope;
using test::write_file;

// The e-Manual's worked example (docs/dynamixel.md): ID 1, LENGTH 5, WRITE,
// 0x0C 0x64 0xAA: the sum 0x123, its low byte 0x23 complemented.
TEST(Dynamixel, ChecksumIsTheEManualsExample) {
  const std::uint8_t params[] = {0x0C, 0x64, 0xAA};
  EXPECT_EQ(dxl::checksum(1, 5, dxl::write, params), 0xDC);
}

// Bit 1 is the angle limit (the protocol page and the SDK), not the Goal
// Position paragraph's 0x01, which is the input-voltage bit.
TEST(Dynamixel, ErrorBitsAsTheProtocolPageNamesThem) {
  EXPECT_EQ(dxl::error_names(0x02), "angle limit");
  EXPECT_EQ(dxl::error_names(0x01), "input voltage");
  EXPECT_EQ(dxl::error_names(0x21), "input voltage, overload");
  EXPECT_EQ(dxl::error_names(0x40), "instruction");
  EXPECT_EQ(dxl::instruction_name(0x83), "SYNC_WRITE");
  EXPECT_EQ(dxl::instruction_name(0x07), "");
}

// A line drawn here, bit by bit: idle high, a start bit, 8 bits LSB first, a
// stop bit (or, to spoil it, a low one), `bit` ticks each.
struct Line {
  Tick bit = 100, t = 1000;
  std::vector<std::pair<Tick, bool>> changes{{0, true}};
  void level(Tick at, bool high) {
    if (changes.back().second != high) changes.emplace_back(at, high);
  }
  void byte(std::uint8_t v, bool stop = true, Tick pause = 0) {
    level(t, false);
    for (int i = 0; i < 8; ++i) level(t + (i + 1) * bit, (v >> i) & 1u);
    level(t + 9 * bit, stop);
    t += 10 * bit + pause;
    if (!stop) {  // held low a while, then idle again
      t += 5 * bit;
      level(t, true);
      t += 5 * bit;
    }
  }
  void feed(UartDecoder& d) const {
    for (const auto& [at, high] : changes) d.level(at, Value{high ? 1u : 0u, true}, static_cast<std::uint32_t>(at));
    d.finish(t + 20 * bit);
  }
};

struct Bytes final : ByteSink {
  std::vector<UartByte> got;
  std::vector<Tick> glitches;
  void on_byte(const UartByte& b) override { got.push_back(b); }
  void on_glitch(Tick t, std::uint32_t, int) override { glitches.push_back(t); }
};

TEST(Uart, DecodesBitsLaidOutByHand) {
  Line line;
  const std::vector<std::uint8_t> sent = {0x55, 0x00, 0xFF, 0xA3, 0x01, 0x80};
  for (auto v : sent) line.byte(v, true, 37);
  for (double bit : {100.0, 0.0}) {  // the bit time given, and measured
    Bytes sink;
    UartDecoder d(bit, sink);
    line.feed(d);
    ASSERT_EQ(sink.got.size(), sent.size()) << "bit " << bit;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      EXPECT_EQ(sink.got[i].value, sent[i]) << i;
      EXPECT_FALSE(sink.got[i].framing_error) << i;
      EXPECT_EQ(sink.got[i].start, 1000 + static_cast<Tick>(i) * 1037);
    }
    EXPECT_NEAR(d.bit_ticks(), 100, 1e-9);
    EXPECT_NEAR(d.timing().mean(), 100, 1e-9);  // each byte has an edge after its start bit (0xFF: its end)
    EXPECT_EQ(d.timing().bytes, 6u);
    EXPECT_EQ(d.measured(), bit == 0);
  }
}

// A measured bit longer than the decoder's longest is no UART's: the same
// bytes laid out at 100 bd (10 ms bits at 1 ns ticks) decode when the bound
// allows them and stay undecoded below 300 bd, the slowest --baud takes. A
// bit of 2^60 ticks (a fuzzed CSV's: 160 of them passed a Tick, UB in the
// packet gap) is refused at any bound, given or learnt.
TEST(Uart, ABitLongerThanTheLongestIsNotLearnt) {
  const std::vector<std::uint8_t> sent = {0x55, 0x00, 0xFF, 0xA3, 0x01, 0x80};
  Line slow;  // the line of DecodesBitsLaidOutByHand, 10^5 times slower
  slow.bit = 10'000'000;
  slow.t = 100'000'000;
  for (auto v : sent) slow.byte(v, true, 3'700'000);  // 0.37 bit between bytes, as above
  Bytes all;
  UartDecoder free(0, all);
  slow.feed(free);
  ASSERT_EQ(all.got.size(), sent.size());
  EXPECT_NEAR(free.bit_ticks(), 1e7, 1e-3);
  Bytes none;
  UartDecoder bounded(0, none, 0, 1.0 / 300 / 1e-9);
  slow.feed(bounded);
  EXPECT_TRUE(none.got.empty());
  EXPECT_EQ(bounded.bit_ticks(), 0);
  Line huge;
  huge.bit = Tick{1} << 60;
  huge.t = 0;
  huge.byte(0x55);
  Bytes n2;
  UartDecoder d(0, n2);
  huge.feed(d);
  EXPECT_TRUE(n2.got.empty());
  EXPECT_EQ(d.bit_ticks(), 0);
  EXPECT_LE(UartDecoder::kLongestBit * 160 + static_cast<double>(kMaxTick), 9.2e18);
}

TEST(Uart, ALowStopBitIsAFramingErrorAndAShortDipNoByte) {
  Line line;
  line.byte(0x42);
  line.byte(0x0F, false);  // stop bit low: framing error
  line.level(line.t, false);  // a 30-tick dip: high again at the start bit's centre (50)
  line.level(line.t + 30, true);
  line.t += 500;
  line.byte(0x24);
  Bytes sink;
  UartDecoder d(100, sink);
  line.feed(d);
  ASSERT_EQ(sink.got.size(), 3u);
  EXPECT_FALSE(sink.got[0].framing_error);
  EXPECT_TRUE(sink.got[1].framing_error);
  EXPECT_EQ(sink.got[1].value, 0x0F);
  EXPECT_EQ(sink.got[2].value, 0x24);
  EXPECT_FALSE(sink.got[2].framing_error);
  EXPECT_EQ(sink.glitches.size(), 1u);
}

// A line that falls and stays low is a byte of 0 with a low stop bit only
// if it rises again; low to the capture's end it is the bus released or
// powered down (a logic analyser still recording), said and never a byte.
TEST(Uart, ALineLowToTheEndIsNoByte) {
  for (const bool rises : {true, false}) {
    SCOPED_TRACE(rises);
    Line line;
    line.byte(0x42);
    line.level(line.t, false);  // falls 10 bits after the byte's start, at 2000
    if (rises) line.level(line.t + 30 * line.bit, true);
    line.t += 40 * line.bit;
    Bytes sink;
    UartDecoder d(100, sink);
    line.feed(d);
    ASSERT_EQ(sink.got.size(), rises ? 2u : 1u);
    EXPECT_EQ(sink.got[0].value, 0x42);
    if (rises) {
      EXPECT_TRUE(sink.got[1].framing_error);  // held low through its stop bit: two drivers, or a break
      EXPECT_EQ(sink.got[1].value, 0);
      EXPECT_EQ(sink.got[1].start, 2000);
      EXPECT_FALSE(d.low_to_end());
    } else {
      ASSERT_TRUE(d.low_to_end());
      EXPECT_EQ(d.low_to_end()->at, 2000);
      EXPECT_EQ(d.low_to_end()->line, 2000u);  // Line gives each change its time as its line
    }
    EXPECT_EQ(d.bytes(), sink.got.size());
  }
}

TEST(Uart, ALineFirstSeenLowWaitsForItsIdleLevel) {
  // the capture opens in the middle of a byte: no start bit is assumed
  Bytes sink;
  UartDecoder d(100, sink);
  d.level(0, {0, true}, 1);
  d.level(350, {1, true}, 2);
  d.level(1000, {0, true}, 3);  // a real start bit: 0x00 with its stop at 1900
  d.level(1900, {1, true}, 4);
  d.finish(5000);
  ASSERT_EQ(sink.got.size(), 1u);
  EXPECT_EQ(sink.got[0].value, 0x00);
  EXPECT_EQ(sink.got[0].start, 1000);
}

struct Packets final : dxl::PacketSink {
  std::vector<dxl::Packet> got;
  std::vector<std::uint8_t> strays;
  void on_packet(const dxl::Packet& p) override { got.push_back(p); }
  void on_stray(const UartByte& b) override { strays.push_back(b.value); }
};

// Bytes 10 ticks each, back to back unless a pause is asked for.
void send(dxl::PacketParser& p, Tick& t, std::initializer_list<int> bytes, Tick pause = 0, bool framing = false) {
  for (int v : bytes) {
    UartByte b;
    b.start = t;
    b.end = t + 10;
    b.value = static_cast<std::uint8_t>(v);
    b.framing_error = framing;
    b.line = static_cast<std::uint32_t>(t);
    p.on_byte(b);
    t += 10;
  }
  t += pause;
}

TEST(Dynamixel, ParserNamesEveryProblem) {
  Packets sink;
  dxl::ParserOptions o;
  o.gap = 100;
  o.response_window = 1000;
  dxl::PacketParser p(sink, o);
  Tick t = 0;
  using P = dxl::Packet::Problem;
  send(p, t, {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC}, 500);  // the e-Manual's example
  send(p, t, {0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC}, 5000);                   // its status: ~(1 + 2 + 0)
  send(p, t, {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDD}, 5000); // checksum off by one
  send(p, t, {0xFF, 0xFF, 0x01, 0x01}, 5000);                               // LENGTH 1
  send(p, t, {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x1E}, 5000);                   // cut by a pause
  send(p, t, {0x12, 0xFF, 0xFF, 0xFF, 0x02, 0x03, 0x03, 0x1E, 0xD9}, 5000); // noise, a third 0xFF, then WRITE [30] and no data
  send(p, t, {0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}, 5000, true);             // PING with bad stop bits
  send(p, t, {0xFF, 0xFF, 0x01, 0x04, 0x03, 0x1E});                         // the capture ends
  p.finish();
  ASSERT_EQ(sink.got.size(), 8u);
  EXPECT_TRUE(sink.got[0].ok());
  EXPECT_FALSE(sink.got[0].status);
  EXPECT_TRUE(sink.got[1].ok());
  EXPECT_TRUE(sink.got[1].status);  // ID 1 answered within the window
  EXPECT_EQ(sink.got[2].problem, P::checksum);
  EXPECT_EQ(sink.got[2].expected, 0xDC);
  EXPECT_EQ(sink.got[3].problem, P::malformed);
  EXPECT_EQ(sink.got[4].problem, P::truncated);
  EXPECT_EQ(sink.got[5].problem, P::malformed) << sink.got[5].why;  // WRITE needs an address and a byte
  EXPECT_EQ(sink.got[5].id, 2);
  EXPECT_EQ(sink.got[6].problem, P::garbled);
  EXPECT_EQ(sink.got[7].problem, P::truncated);
  EXPECT_EQ(sink.strays, (std::vector<std::uint8_t>{0x12, 0xFF}));
}

// A READ soon after an unanswered WRITE to the same servo is the
// controller's, not the servo's answer: a WRITE's status has LENGTH 2.
TEST(Dynamixel, AnAnswerIsAsLongAsItsInstructionAsks) {
  Packets sink;
  dxl::ParserOptions o;
  o.response_window = 10'000;
  dxl::PacketParser p(sink, o);
  Tick t = 0;
  send(p, t, {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x1E, 0x00, 0x02, 0xD6}, 1000);  // WRITE Goal Position 512
  send(p, t, {0xFF, 0xFF, 0x01, 0x04, 0x02, 0x24, 0x02, 0xD2}, 500);         // READ Present Position, 2 bytes
  send(p, t, {0xFF, 0xFF, 0x01, 0x04, 0x00, 0x00, 0x02, 0xF8}, 500);         // its answer: 512
  p.finish();
  ASSERT_EQ(sink.got.size(), 3u);
  EXPECT_FALSE(sink.got[0].status);
  EXPECT_FALSE(sink.got[1].status);
  EXPECT_TRUE(sink.got[1].ok()) << sink.got[1].why;
  EXPECT_TRUE(sink.got[2].status);
  EXPECT_EQ(dxl::reported_position(sink.got[2]), 512);
}

dxl::Packet instruction(std::uint8_t id, std::uint8_t code, std::vector<std::uint8_t> params) {
  dxl::Packet p;
  p.id = id;
  p.code = code;
  p.params = std::move(params);
  p.length = static_cast<std::uint8_t>(p.params.size() + 2);
  p.end = 100;
  return p;
}

// A data register written where its byte would leave past the latest
// instant a capture holds (2^62 ticks): refused at its line, where the
// byte's end had overflowed a Tick. Two bytes written at once, 15 µs (in
// femtoseconds) before it, each 10 µs on the line at the default 1 Mbd: the
// second starts when the first has left, and would end past it.
TEST(Dynamixel, BytesQueuedPastTheLatestInstantAreRefused) {
  const Tick near_end = kMaxTick - 15'000'000'000;  // room for one byte of 10^10 fs, not two
  const std::string vcd = write_file("serial/udr-late.vcd",
      fmt::format("$timescale 1fs $end\n$scope module avr $end\n$var reg 8 u UDR0 $end\n$upscope $end\n"
                  "$enddefinitions $end\n#0\nb0 u\n#{}\nb11111111 u\nb11111111 u\n#{}\n", near_end, near_end + 1));
  auto r = run_servoscope(fmt::format("decode '{}' --signal UDR0", vcd));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.err.find("udr-late.vcd:10: error: the data register is written faster than 1000000 bd carries it"),
            std::string::npos) << r.err;
}

TEST(Dynamixel, GoalsFromWriteSyncWriteAndRegisteredWrites) {
  dxl::ServoModel m;
  std::vector<dxl::GoalWrite> g;
  m.apply(instruction(1, dxl::write, {0x1E, 0xF4, 0x01}), g);  // Goal Position 500, the e-Manual's example value
  m.apply(instruction(1, dxl::write, {0x18, 0x01}), g);        // Torque Enable: no goal
  m.apply(instruction(1, dxl::write, {0x1C, 1, 2, 0x00, 0x02}), g);  // from address 28, covering 30-31: 512
  // SYNC_WRITE of Goal Position and Moving Speed (4 bytes) to IDs 2 and 3
  m.apply(instruction(0xFE, dxl::sync_write, {0x1E, 4, 2, 0x10, 0x00, 0x50, 0x01, 3, 0x20, 0x02, 0x60, 0x03}), g);
  m.apply(instruction(4, dxl::reg_write, {0x1E, 0xFF, 0x03}), g);  // waits for ACTION
  ASSERT_EQ(g.size(), 4u);
  m.apply(instruction(0xFE, dxl::action, {}), g);
  ASSERT_EQ(g.size(), 5u);
  EXPECT_EQ(g[0].position, 500);
  EXPECT_EQ(g[1].position, 512);
  EXPECT_EQ(g[2].id, 2);
  EXPECT_EQ(g[2].position, 0x10);
  EXPECT_EQ(g[3].id, 3);
  EXPECT_EQ(g[3].position, 0x220);
  EXPECT_EQ(g[4].id, 4);
  EXPECT_EQ(g[4].position, 1023);
  EXPECT_FALSE(dxl::ServoModel::misfit(instruction(0xFE, dxl::sync_write, {0x1E, 2, 1, 0, 2, 0})).empty());
}

Spec dynamixel_spec(double baud) {
  return parse_spec(fmt::format(R"(
[dynamixel]
id = 1
baud = {}
update_min_ms = 19
update_max_ms = 21
max_gap_ms = 60
return_delay_us = 500
return_tolerance_us = 50
[end_angle]
zone_deg = 2
max_dwell_s = 0.5
[[state]]
id = 1
angle_deg = 150
[[state]]
id = 7
angle_deg = 90
[[state]]
id = 5
position = 1023
)", baud), "test.toml");
}

std::string write_bus(const DynamixelPlan& plan, const std::string& format, const std::string& name, Femtos sample = 0) {
  const std::string path = (test::temp_dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  WaveOptions w;
  w.pin_name = "DXL";
  w.state_signal = format == "vcd" ? "PORTD" : "";
  w.sample_interval = sample;
  make_wave_writer(format)->write(f, draw_line(plan), w);
  std::fclose(f);
  return path;
}

struct Collect final : SerialListener {
  std::vector<dxl::Packet> packets;
  void on_packet(const dxl::Packet& p, int) override { packets.push_back(p); }
};

// Every packet the generator planned decodes to exactly its bytes, its
// start and its direction, through each format a logic line is kept in.
TEST(DynamixelRoundTrip, EveryPacketAsWritten) {
  const Schedule sched = parse_schedule("0.1s state=1; 0.1s state=7; 0.06s angle=37.5", "--schedule");
  for (double baud : {1e6, 57600.0})
    for (const std::string format : {"vcd", "saleae", "dsview", "sigrok"}) {
      SCOPED_TRACE(fmt::format("{} at {}", format, baud));
      const Spec spec = dynamixel_spec(baud);
      const DynamixelPlan plan = plan_dynamixel(sched, spec, {}, 0, /*read_present=*/true);
      const Femtos sample = format == "vcd" ? 0 : baud > 1e5 ? 50'000'000 : 1'000'000'000;
      const std::string file = write_bus(plan, format, fmt::format("bus-{}-{}.txt", format, baud), sample);
      Collect c;
      SerialOptions o;
      o.signal = format == "vcd" ? "DXL" : "";
      o.baud = baud;
      const SerialCapture cap = read_serial(file, o, c);
      ASSERT_EQ(c.packets.size(), plan.packets.size());
      const double tolerance = format == "vcd" ? 1e-9 : seconds_from_femtos(sample) + 1e-12;
      for (std::size_t i = 0; i < plan.packets.size(); ++i) {
        const auto& got = c.packets[i];
        const auto& want = plan.packets[i];
        std::vector<std::uint8_t> bytes = {0xFF, 0xFF, got.id, got.length, got.code};
        bytes.insert(bytes.end(), got.params.begin(), got.params.end());
        bytes.push_back(got.checksum);
        EXPECT_EQ(bytes, want.bytes) << i;
        EXPECT_TRUE(got.ok()) << i << " " << got.why;
        EXPECT_EQ(got.status, want.status) << i;
        EXPECT_NEAR(cap.timescale.seconds(got.start), seconds_from_femtos(want.start), tolerance) << i;
        if (want.status && want.goal >= 0) {  // the answer to a READ of Present Position
          EXPECT_EQ(dxl::reported_position(got), want.goal) << i;
        } else {
          EXPECT_FALSE(dxl::reported_position(got).has_value()) << i;
        }
      }
      EXPECT_EQ(cap.framing_errors, 0u);
      EXPECT_EQ(cap.strays, 0u);
      EXPECT_NEAR(cap.measured_baud() / baud, 1, 0.01);
    }
}

// A scope's record of the line, with noise and finite edges: the bits come
// through the analog edges; edges slow against a bit are said to be in doubt.
TEST(DynamixelRoundTrip, AScopeRecordThroughItsEdges) {
  const Spec spec = dynamixel_spec(1e6);
  // one update and its answer: 3 ms of record (the test is one of the suite's slowest under ASan otherwise)
  const DynamixelPlan plan = plan_dynamixel(parse_schedule("0.002s state=7", "--schedule"), spec, {});
  for (const double rise : {50e-9, 400e-9}) {
    SCOPED_TRACE(rise);
    const std::string path = (test::temp_dir() / fmt::format("scope-{}.csv", rise)).string();
    std::FILE* f = std::fopen(path.c_str(), "wb");
    WaveOptions w;
    w.sample_interval = 50'000'000;  // 20 MS/s
    w.rise_time = rise;
    w.noise = 0.1;
    make_wave_writer("tek-tds")->write(f, draw_line(plan), w);
    std::fclose(f);
    Collect c;
    SerialOptions o;
    o.baud = 1e6;
    const SerialCapture cap = read_serial(path, o, c);
    ASSERT_EQ(c.packets.size(), plan.packets.size());
    for (std::size_t i = 0; i < plan.packets.size(); ++i) {
      EXPECT_TRUE(c.packets[i].ok());
      EXPECT_EQ(c.packets[i].params, std::vector<std::uint8_t>(plan.packets[i].bytes.begin() + 5, plan.packets[i].bytes.end() - 1));
      // a scope's time 0 is its trigger (the line's first rise): times are compared from the first packet
      EXPECT_NEAR(cap.timescale.seconds(c.packets[i].start - c.packets[0].start),
                  seconds_from_femtos(plan.packets[i].start - plan.packets[0].start), 50e-9);
    }
    const SerialResult r = check_serial(path, {}, spec);
    EXPECT_EQ(r.total(), 0u);
    EXPECT_EQ(r.verdict(), rise < 1e-7 ? "pass" : "uncertain");
    if (rise > 1e-7) {
      ASSERT_EQ(r.doubts.size(), 1u);
      EXPECT_EQ(r.doubts[0].rfind("edges: a 10–90 % transition takes 4", 0), 0u) << r.doubts[0];
    }
  }
}

// A scope on both sides of a bus, one probe each: a slow edge on the
// servo's side alone is said, and of that line. Judged on both lines
// together, its 40 % of a bit had averaged with the controller's 5 % into a
// figure under the 30 % that calls a bit's centre in doubt: a pass.
TEST(DynamixelRoundTrip, AScopeOnEachLineJudgesEachLinesEdges) {
  const Spec spec = dynamixel_spec(1e6);
  const DynamixelPlan plan = plan_dynamixel(parse_schedule("0.002s state=7", "--schedule"), spec, {}, 0, false, true);
  auto lane = [&](int k, double rise) {
    const std::string path = (test::temp_dir() / fmt::format("lane-{}-{}.csv", k, rise)).string();
    std::FILE* f = std::fopen(path.c_str(), "wb");
    WaveOptions w;
    w.sample_interval = 50'000'000;  // 20 MS/s
    w.rise_time = rise;
    w.noise = 0.05;
    w.seed = static_cast<std::uint64_t>(k + 1);
    make_wave_writer("generic")->write(f, draw_line(plan, k), w);
    std::fclose(f);
    std::vector<std::string> lines;
    std::istringstream in(test::read_file(path));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  };
  for (const double rx_rise : {50e-9, 400e-9}) {
    SCOPED_TRACE(rx_rise);
    // the generic writer's time,servo rows, side by side: time,TX,RX
    const std::vector<std::string> tx = lane(0, 50e-9), rx = lane(1, rx_rise);
    ASSERT_EQ(tx.size(), rx.size());
    std::string csv = "time,TX,RX\n";
    for (std::size_t i = 1; i < tx.size(); ++i) {
      const auto a = tx[i].find(','), b = rx[i].find(',');
      ASSERT_EQ(tx[i].substr(0, a), rx[i].substr(0, b)) << i;  // one time grid
      csv += tx[i] + rx[i].substr(b) + "\n";
    }
    const std::string path = write_file(fmt::format("two-scope-{}.csv", rx_rise), csv);
    SerialOptions o;
    o.signal = "TX";
    o.rx = "RX";
    o.baud = 1e6;
    o.response_window = 2'000'000'000'000;
    const SerialResult r = check_serial(path, o, spec);
    EXPECT_EQ(r.total(), 0u);
    EXPECT_EQ(r.statuses, 1u);
    if (rx_rise < 1e-7) {
      EXPECT_EQ(r.verdict(), "pass");
      EXPECT_TRUE(r.doubts.empty()) << r.doubts[0];
    } else {
      EXPECT_EQ(r.verdict(), "uncertain");
      ASSERT_EQ(r.doubts.size(), 1u);
      EXPECT_EQ(r.doubts[0].rfind("edges: on RX, a 10–90 % transition takes 4", 0), 0u) << r.doubts[0];
    }
  }
}

// Each side on its own line (probes on a controller's TX and RX pins): the
// line says the direction, READ answers keep their registers, and a servo
// talking over the instruction is a collision by the overlap alone.
TEST(DynamixelRoundTrip, TwoLinesSayTheDirection) {
  const Spec spec = dynamixel_spec(1e6);
  const Schedule sched = parse_schedule("0.1s state=1; 0.1s state=7", "--schedule");
  auto write = [&](const DynamixelPlan& plan, const std::string& name) {
    const std::string path = (test::temp_dir() / name).string();
    std::FILE* f = std::fopen(path.c_str(), "wb");
    write_two_line_vcd(f, plan, "TXD", "RXD", "PORTD");
    std::fclose(f);
    return path;
  };
  const DynamixelPlan plan = plan_dynamixel(sched, spec, {}, 0, true, true);
  const std::string file = write(plan, "two.vcd");
  Collect c;
  SerialOptions o;
  o.signal = "TXD";
  o.rx = "RXD";
  o.baud = 1e6;
  o.response_window = 0;  // no timing to lean on: the lines alone say who sent what
  read_serial(file, o, c);
  ASSERT_EQ(c.packets.size(), plan.packets.size());
  for (std::size_t i = 0; i < plan.packets.size(); ++i) {
    EXPECT_EQ(c.packets[i].status, plan.packets[i].status) << i;
    EXPECT_TRUE(c.packets[i].ok()) << i;
  }
  o.response_window = 2'000'000'000'000;
  o.state_signal = "PORTD";
  SerialResult r = check_serial(file, o, spec);
  EXPECT_EQ(r.verdict(), "pass");
  EXPECT_EQ(r.presents, 10u);
  EXPECT_EQ(r.statuses, 20u);
  DynamixelImpairments talk_over;
  talk_over.collision = 3;
  r = check_serial(write(plan_dynamixel(sched, spec, talk_over, 0, false, true), "talk-over.vcd"), o, spec);
  std::set<std::string> failed;
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    if (r.counts[i]) failed.insert(fmt::format("{} {}", serial_rule_name(static_cast<SerialRule>(i)), r.counts[i]));
  // the overlap, and the answer that began before the instruction ended
  EXPECT_EQ(failed, (std::set<std::string>{"collision 1", "status-delay 1"}));
  EXPECT_EQ(r.capture.framing_errors, 0u);  // each line is clean: only their overlap tells
}

// The bit time measured from a line whose collision left runs of a third and
// two thirds of a bit (it once took 0.7 bit for the bit and read every byte
// wrong), and the bytes an independent decoder reads: sigrok-cli's uart.
TEST(DynamixelRoundTrip, MeasuredBaudAndSigrokAgree) {
  const Spec spec = dynamixel_spec(1e6);
  DynamixelImpairments collide;
  collide.collision = 1;
  const Schedule sched = parse_schedule("0.06s state=1; 0.04s state=7", "--schedule");
  for (const auto& impair : {DynamixelImpairments{}, collide}) {
    SCOPED_TRACE(impair.collision);
    const DynamixelPlan plan = plan_dynamixel(sched, spec, impair, 0, true);
    // a VCD sigrok-cli 0.7.2 reads: the line alone, no vector
    const std::string line_only = (test::temp_dir() / fmt::format("line-{}.vcd", impair.collision)).string();
    std::FILE* f = std::fopen(line_only.c_str(), "wb");
    WaveOptions w;
    w.pin_name = "DXL";
    make_wave_writer("vcd")->write(f, draw_line(plan), w);
    std::fclose(f);
    struct Bytes final : SerialListener {
      std::vector<int> got;
      void on_packet(const dxl::Packet&, int) override {}
      void on_byte(const UartByte& b) override { got.push_back(b.value); }
    } measured, given;
    SerialOptions o;
    o.signal = "DXL";
    const SerialCapture m = read_serial(line_only, o, measured);
    EXPECT_NEAR(m.baud / 1e6, 1, 0.005);
    o.baud = 1e6;
    read_serial(line_only, o, given);
    EXPECT_EQ(measured.got, given.got);
    if (std::system("command -v sigrok-cli >/dev/null 2>&1") != 0) continue;
    const std::string out = (test::temp_dir() / "sigrok-uart.txt").string();
    ASSERT_EQ(std::system(fmt::format("sigrok-cli -i '{}' -P uart:rx=DXL:baudrate=1000000 -A uart=rx-data > '{}' 2>&1",
                                      line_only, out).c_str()), 0);
    std::vector<int> theirs;
    std::istringstream in(test::read_file(out));
    for (std::string l; std::getline(in, l);)
      if (l.rfind("uart-1: ", 0) == 0) theirs.push_back(std::stoi(l.substr(8), nullptr, 16));
    EXPECT_EQ(given.got, theirs);  // framing errors included: sigrok gives the data bits of those too
    EXPECT_GT(theirs.size(), 100u);
  }
}

// Each impairment the generator draws is found by its rule, and by no other.
TEST(DynamixelRoundTrip, EachImpairmentByItsRuleAlone) {
  const Schedule sched = parse_schedule("0.2s state=1; 0.3s state=7", "--schedule");
  struct Case {
    const char* name;
    DynamixelImpairments impair;
    std::set<std::string> rules;
  };
  const std::vector<Case> cases = {
      {"none", {}, {}},
      {"bad checksum", {.bad_checksum = 4}, {"checksum"}},
      {"dropped status", {.drop_status = 6}, {"status-delay"}},
      {"collision", {.collision = 8}, {"collision"}},
      {"baud +4 %", {.baud_error = 0.04}, {"baud"}},
      {"baud -4 %", {.baud_error = -0.04}, {"baud"}},
  };
  for (double baud : {1e6, 57600.0})
    for (const auto& c : cases) {
      SCOPED_TRACE(fmt::format("{} at {}", c.name, baud));
      const Spec spec = dynamixel_spec(baud);
      const DynamixelPlan plan = plan_dynamixel(sched, spec, c.impair);
      for (const std::string format : {"vcd", "saleae"}) {
        const std::string file = write_bus(plan, format, fmt::format("impair-{}-{}.{}", baud, format, format == "vcd" ? "vcd" : "csv"),
                                           format == "vcd" ? 0 : baud > 1e5 ? 40'000'000 : 500'000'000);
        SerialOptions o;
        o.signal = format == "vcd" ? "DXL" : "";
        if (format == "vcd") o.state_signal = "PORTD";
        const SerialResult r = check_serial(file, o, spec);
        std::set<std::string> failed;
        for (std::size_t i = 0; i < kSerialRuleCount; ++i)
          if (r.counts[i]) failed.insert(std::string(serial_rule_name(static_cast<SerialRule>(i))));
        EXPECT_EQ(failed, c.rules) << format;
        for (const auto& rule : c.rules)
          for (std::size_t i = 0; i < kSerialRuleCount; ++i)
            if (serial_rule_name(static_cast<SerialRule>(i)) == rule) {
              EXPECT_EQ(r.counts[i], 1u) << format << " " << rule;
            }
        EXPECT_EQ(r.verdict(), c.rules.empty() ? "pass" : "fail") << format;
        if (format == "vcd") {
          EXPECT_TRUE(r.checked[static_cast<std::size_t>(SerialRule::state_position)]);
        }
      }
    }
}

// The rules that judge the commands: a goal outside the limits, a state's
// wrong goal, too long at an end, a late status, missing updates.
TEST(DynamixelCheck, CommandRulesFromTheSchedule) {
  Spec spec = dynamixel_spec(1e6);
  spec.dynamixel->ccw_limit = 1000;  // state 5's 1023 is beyond it
  // state 5 (1023) for 0.6 s: over the limit, and 0.6 s at the CCW end (max 0.5 s)
  const Schedule sched = parse_schedule("0.1s state=1; 0.6s state=5; 0.1s state=7; 0.1s off; 0.1s state=7", "--schedule");
  const DynamixelPlan plan = plan_dynamixel(sched, spec, {});
  const std::string file = write_bus(plan, "vcd", "rules.vcd");
  SerialOptions o;
  o.signal = "DXL";
  o.state_signal = "PORTD";
  const SerialResult r = check_serial(file, o, spec);
  auto n = [&](SerialRule rule) { return r.counts[static_cast<std::size_t>(rule)]; };
  EXPECT_EQ(n(SerialRule::goal_limit), 30u);  // every update of state 5
  EXPECT_EQ(n(SerialRule::end_dwell), 1u);
  EXPECT_EQ(n(SerialRule::update_gap), 1u);   // the 0.1 s off: 120 ms without a goal
  EXPECT_EQ(n(SerialRule::update_period), 0u);
  EXPECT_EQ(n(SerialRule::state_position), 0u);  // each state's goal is its own
  EXPECT_EQ(r.total(), 32u);
  // the same bus judged with a tighter return delay: every status is late
  spec.dynamixel->return_delay = 300'000'000'000;
  const SerialResult late = check_serial(file, o, spec);
  EXPECT_EQ(late.counts[static_cast<std::size_t>(SerialRule::status_delay)], late.statuses);
  EXPECT_GT(late.statuses, 30u);
}

// With READs of Present Position, end-dwell holds the position the servo
// reports to the limit too: two runs at the CCW end, one each.
TEST(DynamixelCheck, EndDwellOfThePresentPositionToo) {
  const Spec spec = dynamixel_spec(1e6);
  const Schedule sched = parse_schedule("0.1s state=1; 0.7s state=5; 0.1s state=1", "--schedule");
  const std::string file = write_bus(plan_dynamixel(sched, spec, {}, 0, true), "vcd", "present.vcd");
  SerialOptions o;
  o.signal = "DXL";
  const SerialResult r = check_serial(file, o, spec);
  EXPECT_EQ(r.presents, 45u);
  ASSERT_EQ(r.total(), 2u);
  EXPECT_EQ(r.kept[0].rule, SerialRule::end_dwell);
  EXPECT_EQ(r.kept[0].detail, "the goal held at the CCW limit");
  EXPECT_EQ(r.kept[1].detail, "the present position (as the servo reported it) held at the CCW limit");
  // both from their first write in the zone to the first one out of it: 35 updates of 20 ms
  EXPECT_NEAR(r.capture.timescale.seconds(r.kept[0].measured_ticks), 0.7, 1e-6);
  EXPECT_NEAR(r.capture.timescale.seconds(r.kept[1].measured_ticks), 0.7, 1e-6);
}

// Evidence that cannot say what the spec asks is said to be so, never a pass.
TEST(DynamixelCheck, SaysWhyWhenTheEvidenceDoesNotFit) {
  Spec spec = dynamixel_spec(1e6);
  const Schedule sched = parse_schedule("0.1s state=1; 0.1s state=7", "--schedule");
  const std::string file = write_bus(plan_dynamixel(sched, spec, {}), "vcd", "fit.vcd");
  SerialOptions o;
  o.signal = "DXL";
  // another servo's ID: no goal for this one
  spec.dynamixel->id = 2;
  SerialResult r = check_serial(file, o, spec);
  ASSERT_EQ(r.counts[static_cast<std::size_t>(SerialRule::signal)], 1u);
  EXPECT_NE(r.kept.back().detail.find("10 packets to other IDs: is [dynamixel].id right?"), std::string::npos);
  spec.dynamixel->id = 1;
  // the controller's TX alone (no status drawn) against a servo that answers
  DynamixelPlan quiet = plan_dynamixel(sched, spec, {});
  std::erase_if(quiet.packets, [](const PlannedPacket& p) { return p.status; });
  r = check_serial(write_bus(quiet, "vcd", "tx-only.vcd"), o, spec);
  EXPECT_EQ(r.counts[static_cast<std::size_t>(SerialRule::status_delay)], 10u);  // every update unanswered
  EXPECT_NE(r.kept.front().detail.find("a probe on the controller's TX alone?"), std::string::npos) << r.kept.front().detail;
  // a "state signal" that never holds a state: uncertain, not a pass
  o.state_signal = "DXL";
  r = check_serial(file, o, spec);
  EXPECT_EQ(r.verdict(), "uncertain");
  EXPECT_FALSE(r.checked[static_cast<std::size_t>(SerialRule::state_position)]);
}

TEST(DynamixelCheck, OneGoalHasNoPeriodToPass) {
  const Spec spec = dynamixel_spec(1e6);
  const std::string file = write_bus(plan_dynamixel(parse_schedule("0.01s state=1", "--schedule"), spec, {}), "vcd", "one.vcd");
  SerialOptions o;
  o.signal = "DXL";
  const SerialResult r = check_serial(file, o, spec);
  EXPECT_EQ(r.goals, 1u);
  EXPECT_FALSE(r.checked[static_cast<std::size_t>(SerialRule::update_period)]);
  EXPECT_EQ(r.not_judged[static_cast<std::size_t>(SerialRule::update_period)], "a single goal write: no update period to measure");
}

TEST(DynamixelCheck, NoBusNeverPasses) {
  const Spec spec = dynamixel_spec(1e6);
  const std::string file = write_file("quiet.vcd", "$timescale 1ns $end\n$var wire 1 ! DXL $end\n$enddefinitions $end\n#0\n1!\n#5000000\n");
  const SerialResult r = check_serial(file, {}, spec);
  EXPECT_EQ(r.verdict(), "fail");
  EXPECT_EQ(r.counts[static_cast<std::size_t>(SerialRule::signal)], 1u);
  EXPECT_FALSE(r.checked[static_cast<std::size_t>(SerialRule::baud)]);
  EXPECT_FALSE(r.not_judged[static_cast<std::size_t>(SerialRule::baud)].empty());
}

TEST(DynamixelSpec, RefusesWhatDoesNotFit) {
  auto error = [](const std::string& text) {
    try {
      parse_spec(text, "s.toml");
    } catch (const InputError& e) {
      return format_location(e.where()) + ": " + e.message();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error("[pulse]\nmin_ms = 1\nmax_ms = 2\n[dynamixel]\nid = 1\n"),
            "s.toml:1:1: [pulse] describes a PWM servo; a spec with [dynamixel] gives its timing there");
  EXPECT_NE(error("[dynamixel]\nid = 254\n").find("dynamixel.id must be a whole number 0..253"), std::string::npos);
  EXPECT_NE(error("[dynamixel]\ncw_limit = 600\nccw_limit = 500\n").find("cw_limit < ccw_limit"), std::string::npos);
  EXPECT_NE(error("[dynamixel]\nccw_limit = 800\n[[state]]\nid = 5\nangle_deg = 280\n").find("outside the angle limits"),
            std::string::npos);
  EXPECT_NE(error("[dynamixel]\n[[state]]\nid = 5\nwidth_ms = 1.5\n").find("unknown key 'width_ms'"), std::string::npos);
  EXPECT_NE(error("[dynamixel]\nbaud_rate = 1\n").find("unknown key 'baud_rate'"), std::string::npos);
  const Spec s = parse_spec("[dynamixel]\n[[state]]\nid = 3\nangle_deg = 150\n", "s.toml");
  EXPECT_EQ(s.state(3)->position, 512);  // 150° of 300° over 1023 units, rounded
  EXPECT_EQ(s.dynamixel->baud, 1e6);
}

TEST(DecodeCommand, ListsPacketsAndRefusesNonsense) {
  const std::string dir = test::temp_dir().string();
  auto g = run_servoscope("generate --spec specs/corridor-dynamixel.toml --schedule '0.05s state=3' --to saleae -o '" + dir +
                          "/d.csv'");
  ASSERT_EQ(g.status, 0) << g.err;
  auto d = run_servoscope("decode '" + dir + "/d.csv' --protocol dynamixel");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_NE(d.out.find("-> ID 1   WRITE Goal Position = 563 (165.1°)"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("<- ID 1   status, no error"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("(measured from the shortest bit)"), std::string::npos) << d.out;
  auto j = run_servoscope("decode '" + dir + "/d.csv' --json '" + dir + "/d.jsonl'");
  ASSERT_EQ(j.status, 0) << j.err;
  std::istringstream lines(test::read_file(dir + "/d.jsonl"));
  std::string line;
  int packets = 0;
  while (std::getline(lines, line)) {
    const auto o = nlohmann::json::parse(line);
    if (o.contains("summary")) {
      EXPECT_EQ(o["summary"]["packets"], packets);
    } else {
      ++packets;
      EXPECT_TRUE(o["ok"].get<bool>());
    }
  }
  EXPECT_EQ(packets, 6);  // 3 updates of 20 ms in 50 ms, each answered
  auto bad = run_servoscope("decode '" + write_file("junk.vcd", "$var wire 1 ! a $end\n#1\n") + "'");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("junk.vcd:"), std::string::npos) << bad.err;
  auto baud = run_servoscope("decode '" + dir + "/d.csv' --baud fast");
  EXPECT_EQ(baud.status, 2);
  EXPECT_NE(baud.err.find("'fast' is not a baud"), std::string::npos) << baud.err;
  auto fails = run_servoscope("check '" + dir + "/d.csv' --spec specs/corridor-dynamixel.toml --quiet");
  EXPECT_EQ(fails.status, 0) << fails.out << fails.err;
  auto pwm = run_servoscope("check '" + dir + "/d.csv' --spec specs/corridor-dynamixel.toml --sensors x.csv");
  EXPECT_EQ(pwm.status, 2);
  EXPECT_NE(pwm.err.find("does not apply to a [dynamixel] spec"), std::string::npos) << pwm.err;
}

// What the reader warned of a bus's file is in the check's report, text
// and JSON, as in a PWM check's (a bus check had kept it to itself): here a
// row without a value, which the logic CSV reader skips.
TEST(CheckCommand, ABusCheckSaysWhatTheReaderWarned) {
  const std::string dir = test::temp_dir().string();
  ASSERT_EQ(run_servoscope("generate --spec specs/corridor-dynamixel.toml --schedule '0.05s state=3' --to saleae -o '" + dir +
                           "/w.csv'").status, 0);
  std::istringstream in(test::read_file(dir + "/w.csv"));
  std::string csv;
  int n = 0;
  for (std::string l; std::getline(in, l); ++n) {
    csv += l + "\n";
    if (n == 3) csv += l.substr(0, l.find(',')) + ",\n";  // line 5: the time of line 4 again, no value
  }
  write_file("w2.csv", csv);
  auto c = run_servoscope("check '" + dir + "/w2.csv' --spec specs/corridor-dynamixel.toml --json '" + dir + "/w2.json'");
  EXPECT_EQ(c.status, 0) << c.out;  // the row held no change: nothing is lost
  EXPECT_NE(c.out.find(dir + "/w2.csv:5:13: warning: empty value: row skipped"), std::string::npos) << c.out;
  const auto j = nlohmann::json::parse(test::read_file(dir + "/w2.json"));
  ASSERT_EQ(j["files"][0]["warnings"].size(), 1u) << j.dump();
  EXPECT_EQ(j["files"][0]["warnings"][0]["line"], 5);
  EXPECT_EQ(j["files"][0]["warnings"][0]["message"], "empty value: row skipped");
}

TEST(CheckCommand, ABusInJUnitAnnotationsAndTheSummary) {
  const std::string dir = test::temp_dir().string();
  for (const char* impair : {"--drop-status 1", "--bad-checksum 0"}) {
    auto g = run_servoscope(fmt::format("generate --spec specs/corridor-dynamixel.toml --schedule '0.06s state=3' --to saleae {} "
                                        "-o '{}/{}.csv'", impair, dir, impair + 2));
    ASSERT_EQ(g.status, 0) << g.err;
  }
  const std::string files = fmt::format("'{0}/drop-status 1.csv' '{0}/bad-checksum 0.csv'", dir);
  auto c = run_servoscope("check " + files + " --spec specs/corridor-dynamixel.toml --quiet --annotations github --junit '" +
                          dir + "/bus.xml' --summary '" + dir + "/sum.md'");
  EXPECT_EQ(c.status, 1) << c.err;
  // one JUnit document with a suite per capture
  const std::string xml = test::read_file(dir + "/bus.xml");
  EXPECT_EQ(xml.find("<?xml"), xml.rfind("<?xml"));
  // (12 rules a capture: the eleven of the bus and reach, from the spec's [servo])
  EXPECT_NE(xml.find("<testsuites name=\"servoscope\" tests=\"24\" failures=\"2\" skipped=\"2\">"), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"status-delay\" file=\"" + dir + "/drop-status 1.csv\"><failure"), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"checksum\" file=\"" + dir + "/bad-checksum 0.csv\"><failure"), std::string::npos) << xml;
  EXPECT_NE(c.out.find("::error file=" + dir + "/drop-status 1.csv,line="), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("title=servoscope%3A checksum::"), std::string::npos) << c.out;
  const std::string md = test::read_file(dir + "/sum.md");
  EXPECT_NE(md.find("| status-delay | **FAIL** (1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| checksum | **FAIL** (1) |"), std::string::npos) << md;
}

// The reports of a bus with two faults, against their golden files (run in
// a scratch folder with relative names, so that the paths are the same in
// every checkout); their truth beside them: the faults the generator was told.
TEST(CheckCommand, GoldenReportsOfABus) {
  const std::string dir = (test::temp_dir() / "golden").string();
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(test::source_path("specs/corridor-dynamixel.toml"), dir + "/dxl.toml");
  auto g = run_servoscope("generate --spec dxl.toml --schedule '0.1s state=3; 0.1s state=7' --state-signal PORTD "
                          "--drop-status 2 --bad-checksum 6 --read-present -o bus.vcd", dir);
  ASSERT_EQ(g.status, 0) << g.err;
  auto c = run_servoscope("check bus.vcd --spec dxl.toml --signal DXL --state-signal PORTD --json bus.json --junit bus.xml", dir);
  EXPECT_EQ(c.status, 1) << c.err;
  // update 2's WRITE ends at 41.09 ms: no answer (its READ 2 ms later is no status); update 6 is 121 ms in
  EXPECT_NE(c.out.find("violation: status-delay at 0.04109000 s (state 3 ⊤): no status came"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("violation: checksum at 0.12100000 s"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("malformed       pass"), std::string::npos) << c.out;  // the READ's answer is not taken for an instruction
  test::golden("dynamixel-check.txt", c.out);
  test::golden("dynamixel-check.json", test::read_file(dir + "/bus.json"));
  test::golden("dynamixel-check.junit.xml", test::read_file(dir + "/bus.xml"));
  auto d = run_servoscope("decode bus.vcd --state-signal PORTD --baud 1M", dir);
  EXPECT_EQ(d.status, 0) << d.err;
  test::golden("dynamixel-decode.txt", d.out);
}

// scan, which looks for servo signals, points at decode for a serial line
TEST(ScanCommand, NamesASerialLine) {
  const std::string dir = test::temp_dir().string();
  for (const char* baud : {"1000000", "57600"}) {
    const std::string spec = write_file(fmt::format("b{}.toml", baud), fmt::format("[dynamixel]\nbaud = {}\n", baud));
    auto g = run_servoscope(fmt::format("generate --spec '{}' --schedule '0.05s angle=150' --to saleae -o '{}/s{}.csv'", spec, dir, baud));
    ASSERT_EQ(g.status, 0) << g.err;
    auto s = run_servoscope(fmt::format("scan '{}/s{}.csv'", dir, baud));
    EXPECT_EQ(s.status, 0) << s.err;
    EXPECT_NE(s.out.find(fmt::format("Channel 0 looks like a {} bd serial line (its shortest pulse is one bit): servoscope decode",
                                     baud)), std::string::npos) << s.out;
  }
  // a servo's pulses are not taken for one
  auto pwm = run_servoscope("scan captures/simavr/sweep.vcd");
  EXPECT_EQ(pwm.out.find("serial line"), std::string::npos) << pwm.out;
}

TEST(PlotCommand, DrawsTheGoalTimelineWithItsViolations) {
  const std::string dir = test::temp_dir().string();
  auto g = run_servoscope("generate --spec specs/corridor-dynamixel.toml --schedule '0.2s state=1; 0.2s state=7' "
                          "--state-signal PORTD -o '" + dir + "/p.vcd'");
  ASSERT_EQ(g.status, 0) << g.err;
  // judged against a spec whose state 7 is elsewhere: the plot marks those goals
  const std::string spec = write_file("moved.toml", "[dynamixel]\nupdate_min_ms = 19\nupdate_max_ms = 21\n[[state]]\nid = 1\n"
                                                    "angle_deg = 150\n[[state]]\nid = 7\nangle_deg = 100\n");
  auto p = run_servoscope("plot '" + dir + "/p.vcd' --signal DXL --state-signal PORTD --spec '" + spec + "' -o '" + dir +
                          "/goals.svg'");
  EXPECT_EQ(p.status, 1) << p.err;  // drawn, with violations
  const std::string svg = test::read_file(dir + "/goals.svg");
  EXPECT_NE(svg.find("goal position (degrees"), std::string::npos);
  EXPECT_NE(svg.find("FAIL (8 violations)"), std::string::npos);  // state 7's 10 goals but the 2 of its latency window
  EXPECT_NE(svg.find("state-position / goal-limit"), std::string::npos);
  // check draws the same into --plot DIR and the HTML report
  std::filesystem::create_directories(dir + "/plots");
  auto c = run_servoscope("check '" + dir + "/p.vcd' --signal DXL --state-signal PORTD --spec '" + spec + "' --plot '" + dir +
                          "/plots' --html '" + dir + "/r.html' --quiet");
  EXPECT_EQ(c.status, 1) << c.err;
  EXPECT_NE(test::read_file(dir + "/plots/p-goals.svg").find("FAIL (8 violations)"), std::string::npos);
  const std::string html = test::read_file(dir + "/r.html");
  EXPECT_NE(html.find("FAIL — 1 capture: 0 passed, 1 failed"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("state-position  FAIL 8"), std::string::npos);
}

}  // namespace
}  // namespace servoscope

// A Dynamixel whose positions are not the AX-12A's: an MX-28 spec
// (position_max 4095 over 360°, the e-Manual's 0.088° a unit) makes 180° the
// goal 2048, which generate writes and check reads back, in the spec's units
// and degrees.
TEST(DynamixelSpec, AnMx28SpecWritesAndChecksItsOwnUnits) {
  const std::string spec = servoscope::test::write_file(
      "mx28.toml", "name = \"MX-28\"\n[dynamixel]\nposition_max = 4095\nposition_max_deg = 360\n"
                   "[[state]]\nid = 1\naction = \"ahead\"\nangle_deg = 180\n");
  const std::string vcd = (servoscope::test::temp_dir() / "mx28.vcd").string();
  ASSERT_EQ(servoscope::test::run_servoscope(fmt::format("generate --spec '{}' --schedule '0.2s state=1' --state-signal PORTD "
                                                         "-o '{}'", spec, vcd)).status, 0);
  const auto r = servoscope::test::run_servoscope(fmt::format("check '{}' --spec '{}' --signal DXL --state-signal PORTD", vcd, spec));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("goal positions 2048..2048 units (180.0..180.0°), limits 0..4095"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("goal 2048..2048 (spec 2048)"), std::string::npos) << r.out;
}
