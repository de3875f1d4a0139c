// A servo's timing spec, read from TOML (schema in specs/README.md). Every
// duration is held in femtoseconds so comparisons with capture ticks are exact.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "servoscope/para/para.hpp"
#include "servoscope/read/evidence.hpp"
#include "servoscope/base/time.hpp"
#include "servoscope/serial/dynamixel.hpp"
#include "servoscope/horn/servo.hpp"

namespace servoscope {

// [[state]]: what one Para-analyzer state commands, as a pulse window.
struct StateSpec {
  int id = 0;               // 1..12
  std::string action;
  std::optional<double> angle_deg;
  Femtos width = 0;         // from width_ms, or from angle_deg through [angle]
  Femtos tolerance = 0;     // tolerance_us, default [pulse].tolerance_us
  int position = -1;        // a Dynamixel servo: the goal position (units) from angle_deg or position
  int position_tolerance = 0;
  std::uint32_t line = 0;
  Femtos lo() const { return width - tolerance; }
  Femtos hi() const { return width + tolerance; }
};

// [dynamixel]: a serial servo (ROBOTIS AX-12A, Protocol 1.0) instead of a
// PWM one; docs/dynamixel.md has the figures and their sources.
struct DynamixelSpec {
  int id = 1;
  double baud = 1e6;                 // the AX-12A's default, 2 M/(1 + 1)
  double baud_tolerance = 0.03;      // the e-Manual: under 3 % does not disturb the link
  dxl::PositionMap positions;          // units ↔ degrees (position_max, position_max_deg)
  int cw_limit = 0, ccw_limit = 1023;  // units; the goal must stay within (default: 0..position_max)
  int position_tolerance = 0;        // units a state's goal may be off
  bool has_update = false;           // update_min_ms/update_max_ms given
  Femtos update_nominal = 20'000'000'000'000, update_min = 0, update_max = 0;
  bool has_gap = false;
  Femtos max_gap = 0;                // longest time without a goal write
  bool status = true;                // the servo answers (Status Return Level 2, the default)
  Femtos return_delay = 500'000'000'000;    // Return Delay Time: 250 × 2 µs by default
  Femtos return_tolerance = 100'000'000'000;
  std::uint64_t min_goals = 1;       // fewer goal writes fail rule `signal`
};

struct Spec {
  std::string path;
  std::string name;

  std::optional<DynamixelSpec> dynamixel;  // set: a serial servo; the [pulse] figures below are unused

  // [pulse]: the manufacturer's pulse range and how far beyond it is allowed
  Femtos pulse_min = 0, pulse_max = 0, tolerance = 0;
  // [pulse].min_count: fewer complete pulses than this fail rule `signal`
  std::uint64_t min_pulses = 1;

  // [period]: frame period limits; optional (rule `period` is off without it)
  bool has_period = false;
  Femtos period_nominal = 0, period_min = 0, period_max = 0;
  // [period].max_gap_ms: longest time without a rising edge (rule `frame-gap`)
  bool has_gap = false;
  Femtos max_gap = 0;

  // [angle]: min_deg at pulse_min, linear to max_deg at pulse_max
  double angle_min = 0.0, angle_max = 180.0;

  // [servo]: the servo's mechanics, for the horn model and its rules
  // (stall, reach, buzz; end-dwell then on the horn's angle)
  std::optional<ServoSpec> servo;
  // [displacement]: the robot's track, with a world file (check --world):
  // the least clearance from its footprint to a wall (unset: reported, not judged)
  std::optional<double> min_clearance_m;
  std::uint32_t displacement_line = 0;

  // [end_angle]: optional (rule `end-dwell` is off without it)
  bool has_end_dwell = false;
  double zone_deg = 0.0;
  Femtos max_dwell = 0;

  // [para]: the Para-analyzer's control values and chain, and how long a
  // state change may take to reach the pulse (frames)
  pa_control control = PA_CONTROL_DEFAULT;
  para::Chain chain = para::Chain::canonical;
  int latency_periods = 2;
  std::vector<StateSpec> states;  // sorted by id
  EvidenceSpec evidence;

  // [regression]: how far `servoscope diff` lets a new run of the same
  // firmware move from an earlier one before it is a regression
  Femtos max_mean_shift = 2'000'000'000;      // mean width, per signal (per state when states are known): 2 µs
  Femtos max_extreme_shift = 5'000'000'000;   // shortest and longest width: 5 µs
  Femtos max_jitter_increase = 1'000'000'000; // standard deviation of the period: 1 µs
  Femtos max_settling_increase = 20'000'000'000'000;  // with [servo]: a state's longest horn settling, 20 ms (a frame)

  const StateSpec* state(int id) const;
  double angle_of(double width_s) const;
  // The end zone as a pulse-width distance from pulse_min / pulse_max.
  Femtos end_zone_width() const;
};

// Throws InputError located at the offending line of the spec file.
Spec load_spec(const std::string& path);
// The same from the spec's text; `path` names it in messages.
Spec parse_spec(const std::string& text, const std::string& path);

}  // namespace servoscope
