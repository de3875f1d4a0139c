// A Dynamixel bus a schedule commands, with known truth: every update
// period the controller writes the goal position (WRITE to Goal Position,
// address 30) and the servo answers with a status packet after its return
// delay, both on the one half-duplex line, drawn bit by bit (8N1, idle
// high) as the high stretches of a pulse train, so the VCD and logic-CSV
// writers draw it. Impairments, each at one update: a wrong checksum, a
// status that never comes, a second servo answering at once (the line is
// low while either drives it low), and a baud off by a fraction throughout.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_GENERATE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "servoscope/check/spec.hpp"
#include "servoscope/generate/pulse_train.hpp"
#include "servoscope/generate/schedule.hpp"

namespace servoscope {

struct DynamixelImpairments {
  int bad_checksum = -1;   // the update (0-based) whose instruction's checksum is wrong
  int drop_status = -1;    // the update whose status never comes
  int collision = -1;      // the update whose status two servos send at once; on two lines, the
                           // servo answering 3.3 bits before the instruction has ended
  double baud_error = 0;   // the line's baud this fraction off the nominal (0.04: 4 % fast)
};

struct PlannedPacket {
  Femtos start = 0;        // the first start bit's falling edge
  std::vector<std::uint8_t> bytes;
  bool status = false;
  int state = 0;           // the state in force (0: none)
  int goal = -1;           // an instruction: the goal position written; a READ's answer: the position reported
  bool corrupt = false;    // an impairment was applied to it
};

struct DynamixelPlan {
  double baud = 0;         // as drawn (the nominal times 1 + baud_error)
  std::vector<PlannedPacket> packets;
  std::vector<StateChange> states;
  Femtos end = 0;
};

// Throws InputError at a segment the spec cannot turn into a goal position
// (a width, or a state it does not define).
// `read_present`: 2 ms into each update (or 100 µs after its status, on a
// slow line) the controller also READs Present Position (address 36, two
// bytes), and the servo answers with the goal of that update as reached
// (the model: it gets there that fast).
DynamixelPlan plan_dynamixel(const Schedule& schedule, const Spec& spec, const DynamixelImpairments& impair,
                             Femtos period = 0, bool read_present = false, bool two_lines = false);

// The line's high stretches as pulses (the writers' input): the line rises
// 100 µs in, idles high, is low for every 0 bit and start bit, and is
// released (falls) at the very end, where no byte can follow.
// `lane`: -1 every packet (the one half-duplex wire); 0 the instructions
// alone (the controller's TX), 1 the statuses alone (the servo's side).
PulseTrain draw_line(const DynamixelPlan& plan, int lane = -1);

// A VCD of the two sides on their own pins, `tx` and `rx` (and the state as
// an 8-bit `state` signal when named), on a 1 ns grid: what a logic analyser
// probing a controller's TX and RX pins records.
void write_two_line_vcd(std::FILE* out, const DynamixelPlan& plan, const std::string& tx, const std::string& rx,
                        const std::string& state);

}  // namespace servoscope
