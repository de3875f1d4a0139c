// A Dynamixel servo's bus against its spec ([dynamixel], specs/README.md),
// packet by packet in constant memory:
//   signal          fewer goal-position writes to the servo than min_goals
//   checksum        a packet whose bytes arrived whole but whose checksum disagrees
//   malformed       a packet cut short, or too short, or whose parameters do not fit its instruction
//   baud            the bit time the line's edges show off the spec's baud by more than the tolerance
//   goal-limit      a goal position outside the CW..CCW angle limits
//   update-period   goal write to goal write outside update_min..update_max
//   update-gap      no goal write for longer than max_gap (not also an update-period)
//   status-delay    the status came earlier or later than the return delay ± tolerance, or not at all
//   collision       bytes whose stop bit was low: two drivers on the half-duplex line at once
//   state-position  after the latency window, a goal that is not its state's position
//   end-dwell       the goal, or the present position the servo reports, held within zone_deg
//                   of an angle limit for longer than max_dwell
//   reach           with [servo]: a goal replaced before the horn model's horn, turning at
//                   the Moving Speed in force, came within reach_tolerance_deg of it
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/horn/horn_figures.hpp"
#include "servoscope/measure/pulse.hpp"
#include "servoscope/serial/serial_capture.hpp"

namespace servoscope {

enum class SerialRule : std::uint8_t {
  signal, checksum, malformed, baud, goal_limit, update_period, update_gap, status_delay, collision, state_position,
  end_dwell, reach
};
inline constexpr std::size_t kSerialRuleCount = 12;
std::string_view serial_rule_name(SerialRule r);

struct SerialViolation {
  SerialRule rule = SerialRule::checksum;
  Tick at = 0;
  std::uint32_t line = 0;
  int state = -1;
  // a duration (ticks) against a limit (femtoseconds), or a number (units, a
  // ratio) against a number; `relation`: measured relation limit
  Tick measured_ticks = -1;
  Femtos limit_fs = 0;
  double measured = 0, limit = 0;
  char relation = '>';
  std::string detail;  // what the numbers do not say ("checksum 0x12, its bytes give 0x34")
};

struct SerialResult {
  SerialCapture capture;
  std::vector<SerialViolation> kept;  // the first `max_violations` of each rule
  std::array<std::uint64_t, kSerialRuleCount> counts{};
  std::array<bool, kSerialRuleCount> checked{};
  std::array<std::string, kSerialRuleCount> not_judged;  // why a rule that applies was not judged
  std::uint64_t instructions = 0, statuses = 0, goals = 0, other_ids = 0;
  std::uint64_t presents = 0;  // Present Positions the servo reported (answers to READ)
  DurationStats update, response;  // goal to goal, instruction end to status start (ticks)
  int min_goal = -1, max_goal = -1;
  // The goals written, in order, as runs of one position (what a diff
  // without states compares); at most kGoalRuns runs, then `goal_runs_cut`.
  struct GoalRun {
    int position = 0;
    std::uint64_t writes = 0;
  };
  static constexpr std::size_t kGoalRuns = 4096;
  std::vector<GoalRun> goal_runs;
  bool goal_runs_cut = false;
  struct StateFigures {
    std::uint64_t goals = 0, settling = 0;
    int min = -1, max = -1;
    std::uint64_t violations = 0;
  };
  std::array<StateFigures, 13> states{};
  // With [servo]: the horn model's figures from the goal positions (a
  // prediction, not a measurement), and each state's settling on the horn.
  std::optional<HornFigures> horn;
  std::array<DurationStats, 13> horn_settling;
  std::array<std::uint64_t, 13> horn_unsettled{};
  std::string state_source;
  std::vector<std::string> doubts;  // why a figure cannot be trusted: never a plain pass
  // With a world (check --world): the robot's track judged as a pulse
  // check judges it (collision, clearance, progress: displacement.hpp),
  // apart from the bus's rules, whose `collision` is two drivers at once.
  std::optional<FileResult> track;
  std::uint64_t total() const;
  std::string_view verdict() const { return total() ? "fail" : doubts.empty() ? "pass" : "uncertain"; }
  bool passed() const { return total() == 0 && doubts.empty(); }
};

// Reads `file` and judges it; `options.baud` 0 takes the spec's. Throws InputError.
SerialResult check_serial(const std::string& file, SerialOptions options, const Spec& spec,
                          std::size_t max_violations = 1000, SerialListener* also = nullptr, const World* world = nullptr);

}  // namespace servoscope
