// The spec's rules, applied pulse by pulse in constant memory.
//   signal       the chosen signal holds fewer complete pulses than the spec
//                asks ([pulse].min_count, default 1): no pulses never passes,
//                so a wrong --signal, a dead pin or an unplugged probe fails
//   pulse-width  width outside [min − tolerance, max + tolerance]
//   period       rise-to-rise outside [period.min, period.max]
//   frame-gap    no rising edge for longer than max_gap (a rise-to-rise this
//                long is a frame-gap, not also a period violation)
//   end-dwell    a run of consecutive pulses inside the end zone of one end
//                lasting longer than max_dwell: from the first such rise to
//                the rise that leaves the zone, or to the last such fall when
//                the signal stops (gap or end of capture)
// The state rules (state-width, state-latency, para-state) live in
// states.hpp; the horn's (stall, reach, buzz, and end-dwell on the horn's
// angle when the spec has [servo]) in horn_stage.hpp; every violation
// carries the Para-analyzer state in force.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <array>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "servoscope/measure/pulse.hpp"
#include "servoscope/check/spec.hpp"

namespace servoscope {

enum class Rule : std::uint8_t {
  signal,
  pulse_width,
  period,
  frame_gap,
  end_dwell,
  state_width,
  state_latency,
  para_state,
  register_mismatch,
  // on the horn model's angle, with a [servo] table (horn_stage.hpp)
  stall,
  reach,
  buzz,
  // on the robot's track, with a world file (displacement.hpp)
  collision,
  clearance,
  progress
};
inline constexpr std::size_t kRuleCount = 15;
inline constexpr std::size_t kBaseRules = 5;  // the rules every spec has; the rest need states or registers
std::string_view rule_name(Rule r);
inline bool is_optional_rule(Rule r) { return static_cast<std::size_t>(r) >= kBaseRules; }

struct Violation {
  Rule rule = Rule::pulse_width;  // signal: at = the capture's start, measured = its span
  Tick at = 0;           // the rise concerned, or where the gap or run starts
  Tick measured = 0;     // ticks
  Femtos limit = 0;
  char relation = '>';   // measured `relation` limit
  std::uint32_t line = 0;  // source line of `at`
  int state = -1;          // Para-analyzer state in force at `at`; -1 unknown
  int expected = -1;       // para-state: the state the Para-analyzer gives (-1: none)
  std::uint64_t pulses = 0;  // signal: the complete pulses found (its limit is the fewest the spec asks)
  // The horn's rules: stall, the command's angle and the stop it presses on;
  // reach, the command's angle and the nearest the horn came; buzz, the
  // largest pulse-to-pulse step (degrees) and the deadband's.
  double angle = 0, angle_limit = 0;
  // The track's rules: where the robot was (metres); clearance, the least
  // distance from its footprint to a wall and the spec's limit; collision,
  // the wall's line in the world file (in `line`'s stead: not the capture's).
  double x_m = 0, y_m = 0, metres = 0, metres_limit = 0;
  std::uint32_t world_line = 0;
};

// Every violation counted; the first `cap` of each rule kept, in the order
// found (0 = keep all), so that a flood of one rule never hides another.
class ViolationLog {
 public:
  explicit ViolationLog(std::size_t cap = 1000) : cap_(cap) {}
  void add(const Violation& v);
  const std::vector<Violation>& kept() const { return kept_; }
  std::uint64_t count(Rule r) const { return counts_[static_cast<std::size_t>(r)]; }
  std::uint64_t total() const;
  // violations of every rule attributed to state s (0..12)
  std::uint64_t count_in_state(int s) const;
  std::uint64_t count_in_state(int s, Rule r) const {
    return by_state_[static_cast<std::size_t>(s)][static_cast<std::size_t>(r)];
  }
  bool complete() const { return kept_.size() == total(); }
  std::size_t cap() const { return cap_; }
  // Told of every violation as it is found, kept or not (a live watch prints
  // each at once); none by default.
  void set_observer(std::function<void(const Violation&)> f) { observer_ = std::move(f); }

 private:
  std::function<void(const Violation&)> observer_;
  std::size_t cap_;
  std::vector<Violation> kept_;
  std::array<std::uint64_t, kRuleCount> counts_{};
  std::array<std::array<std::uint64_t, kRuleCount>, 13> by_state_{};
};

class Checker final : public PulseSink {
 public:
  Checker(const Spec& spec, Timescale ts, ViolationLog& log);
  bool enabled(Rule r) const { return enabled_[static_cast<std::size_t>(r)]; }
  void begin(Tick start) { start_ = start; }
  // The state in force at the rise of the next pulse given (-1: unknown).
  void set_state(int state) { state_ = state; }
  void on_pulse(const Pulse& p) override;
  void end(Tick end);

 private:
  void close_run(Tick end);

  const Spec& spec_;
  ViolationLog& log_;
  std::array<bool, kRuleCount> enabled_{};
  // limits in ticks of this capture (exact: see Timescale::floor_ticks)
  Tick width_lo_, width_hi_, period_lo_ = 0, period_hi_ = 0, gap_ = 0, zone_lo_ = 0, zone_hi_ = 0, dwell_ = 0;
  Tick start_ = 0;
  bool have_rise_ = false;
  Tick last_rise_ = 0;
  std::uint32_t last_line_ = 0;
  int run_end_ = 0;  // -1 low end, +1 high end, 0 none
  Tick run_start_ = 0, run_last_fall_ = 0;
  std::uint32_t run_line_ = 0;
  int state_ = -1, last_state_ = -1, run_state_ = -1;
  std::uint64_t pulses_ = 0;
};

}  // namespace servoscope
