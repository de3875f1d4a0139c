// Dynamixel Protocol 1.0 (docs/dynamixel.md has every figure and its source
// in the ROBOTIS e-Manual): UART bytes to packets, and packets to what they
// command a servo to do.
//   instruction  FF FF ID LENGTH INSTRUCTION PARAM… CHECKSUM
//   status       FF FF ID LENGTH ERROR PARAM… CHECKSUM
//   CHECKSUM = ~(ID + LENGTH + INSTRUCTION/ERROR + ΣPARAM) & 0xFF
// Both kinds look alike on the wire; on one half-duplex line a packet is a
// status when it comes from the ID the last instruction addressed, within
// the response window after it, and is as long as that instruction's answer
// must be (LENGTH 2, or 2 + the count a READ asked for): a controller that
// sends a READ soon after a WRITE is not taken for the servo answering.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_SERIAL
#include "servoscope/base/stage.hpp"
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/serial/uart.hpp"

namespace servoscope::dxl {

inline constexpr std::uint8_t kBroadcast = 0xFE;
enum Instruction : std::uint8_t {
  ping = 0x01, read = 0x02, write = 0x03, reg_write = 0x04, action = 0x05, reset = 0x06,
  sync_write = 0x83, bulk_read = 0x92
};
// Control-table addresses (AX-12A) the decode names.
enum Address : std::uint8_t {
  return_delay = 5, cw_limit = 6, ccw_limit = 8, torque_enable = 24, goal_position = 30, moving_speed = 32,
  present_position = 36
};

std::string_view instruction_name(std::uint8_t code);  // "WRITE"; "" for a code Protocol 1.0 does not define
std::string_view register_name(std::uint8_t address);  // "Goal Position"; "" for the others
int register_size(std::uint8_t address);               // 2 for the two-byte registers named, else 1
// The status error bits set in `error`, named as the e-Manual does, joined by ", ".
std::string error_names(std::uint8_t error);
std::uint8_t checksum(std::uint8_t id, std::uint8_t length, std::uint8_t code, std::span<const std::uint8_t> params);

// A servo's map from position units to degrees: `max` units are `max_deg`
// degrees, linearly from 0. The AX-12A's by default (0..1023 over 0..300°, a
// unit 0.2933°); a spec's [dynamixel] sets another (an MX-28: 4095 over 360°).
struct PositionMap {
  int max = 1023;
  double max_deg = 300;
  double degrees(int units) const { return units * max_deg / max; }
  int units_of(double deg) const { return static_cast<int>(std::lround(deg * max / max_deg)); }
};

struct Packet {
  enum class Problem : std::uint8_t {
    none,
    checksum,   // the bytes arrived whole, the checksum disagrees
    truncated,  // the bytes stopped (a gap, or the end of the capture) before LENGTH said
    malformed,  // LENGTH too short for any packet, or parameters that do not fit the instruction
    garbled     // a byte of it had a framing error: two drivers at once, or the wrong baud
  };
  Tick start = 0, end = 0;  // first byte's start edge, last byte's end
  std::uint32_t line = 0;
  std::uint8_t id = 0, length = 0, code = 0;  // code: the instruction, or a status's error bits
  std::vector<std::uint8_t> params;
  std::uint8_t checksum = 0, expected = 0;
  std::size_t bytes = 0;
  Problem problem = Problem::none;
  bool status = false;  // servo → controller (by the timing: see the header's comment)
  int read_address = -1;  // a status answering a READ: the address its data starts at
  std::string why;      // the problem in words
  bool ok() const { return problem == Problem::none; }
};
std::string_view problem_name(Packet::Problem p);

class PacketSink {
 public:
  virtual ~PacketSink() = default;
  virtual void on_packet(const Packet& p) = 0;
  // A byte outside any packet (noise, a lost header, a glitch's debris).
  virtual void on_stray(const UartByte& /*b*/) {}
};

struct ParserOptions {
  Tick gap = 0;              // bytes of one packet come closer than this (0: any gap)
  Tick response_window = 0;  // a status starts at most this long after its instruction ends
  int direction = 0;         // 0 told by the timing; 1 every packet an instruction, 2 a status (a line each side)
};

// Bytes (in time order) to packets, in constant memory.
class PacketParser final : public ByteSink {
 public:
  PacketParser(PacketSink& sink, ParserOptions options) : sink_(sink), o_(options) {}
  void on_byte(const UartByte& b) override;
  void finish();

 private:
  void emit(Packet::Problem problem, std::string why);
  void reset();

  PacketSink& sink_;
  ParserOptions o_;
  enum class State : std::uint8_t { header1, header2, id, length, body };
  State state_ = State::header1;
  Packet p_;
  std::vector<UartByte> pending_;  // header bytes not yet known to start a packet
  Tick last_end_ = 0;
  bool garbled_ = false;
  // the last instruction that expects an answer: its ID, end, and a READ's address
  struct Asked {
    std::uint8_t id;
    Tick end;
    int read_address;
    unsigned answer_length;  // the LENGTH its status must have
  };
  std::optional<Asked> asked_;
};

// What a packet commands a servo to do with its goal position: WRITE and
// SYNC_WRITE set it at once, REG_WRITE at the next ACTION.
struct GoalWrite {
  Tick at = 0;
  std::uint8_t id = 0;
  int position = 0;  // units
  std::uint32_t line = 0;
};

// The Present Position a status packet reports, answering a READ of address
// 36 (two bytes, low first): where the servo says it is.
std::optional<int> reported_position(const Packet& p);

class ServoModel {
 public:
  // The goal positions packet `p` sets (none for a packet with a problem, a
  // status, or one that writes no goal).
  void apply(const Packet& p, std::vector<GoalWrite>& out);
  // Parameters that do not fit the instruction ("" = they fit).
  static std::string misfit(const Packet& p);

 private:
  std::array<std::optional<int>, 254> registered_{};  // REG_WRITE's goal awaiting ACTION, per ID
};

}  // namespace servoscope::dxl
