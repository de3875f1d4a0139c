#include "servoscope/check/serial_check.hpp"

#include "displacement_stage.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <array>
#include <optional>

#include "servoscope/horn/horn_follow.hpp"
#include "servoscope/horn/horn_model.hpp"

namespace servoscope {

std::string_view serial_rule_name(SerialRule r) {
  static constexpr std::string_view names[] = {"signal", "checksum", "malformed", "baud", "goal-limit",
                                               "update-period", "update-gap", "status-delay", "collision",
                                               "state-position", "end-dwell", "reach"};
  return names[static_cast<std::size_t>(r)];
}

std::uint64_t SerialResult::total() const {
  std::uint64_t n = 0;
  for (auto c : counts) n += c;
  return n + (track ? track->violations.total() : 0);
}

namespace {

class SerialChecker final : public SerialListener {
 public:
  SerialChecker(const Spec& spec, SerialResult& r, std::size_t cap, SerialListener* also)
      : spec_(spec), d_(*spec.dynamixel), r_(r), cap_(cap), also_(also) {}

  void on_start(const SerialCapture& c) override {
    ts_ = c.timescale;
    auto& on = r_.checked;
    for (auto rule : {SerialRule::signal, SerialRule::checksum, SerialRule::malformed, SerialRule::goal_limit})
      on[idx(rule)] = true;
    on[idx(SerialRule::update_period)] = d_.has_update;
    on[idx(SerialRule::update_gap)] = d_.has_gap;
    on[idx(SerialRule::end_dwell)] = spec_.has_end_dwell;
    if (c.register_trace) {
      for (auto rule : {SerialRule::baud, SerialRule::collision})
        r_.not_judged[idx(rule)] = "the capture holds the bytes the firmware wrote to its USART, not the line: "
                                   "no bit timing or framing to see";
      if (d_.status)
        r_.not_judged[idx(SerialRule::status_delay)] = "the capture holds the controller's USART writes only: the "
                                                      "servo's answers are not in it";
    } else {
      on[idx(SerialRule::baud)] = on[idx(SerialRule::collision)] = true;
      on[idx(SerialRule::status_delay)] = d_.status;
    }
    if (!spec_.states.empty() && !states_known_) {
      r_.not_judged[idx(SerialRule::state_position)] = "the spec has [[state]] positions but no state signal was given (--state-signal)";
    } else if (!spec_.states.empty()) {
      on[idx(SerialRule::state_position)] = true;
    }
    if (spec_.has_end_dwell) {
      zone_ = d_.positions.units_of(spec_.zone_deg);
      dwell_ = ts_.floor_ticks(spec_.max_dwell);
    }
    latency_ = ts_.ceil_ticks(d_.update_nominal * spec_.latency_periods);
    if (spec_.servo) {
      // the horn model from the goal positions: commands in degrees
      on[idx(SerialRule::reach)] = true;
      tally_.emplace(*spec_.servo, ts_);
      follow_.emplace(*spec_.servo);
      follow_->on_miss = [this](const HornMiss& m) {
        SerialViolation v = base(SerialRule::reach, m.at, 0, m.state);
        v.measured_ticks = m.held;
        v.limit_fs = m.need;
        v.relation = '<';
        v.detail = fmt::format("the goal {:.1f}° held less than the horn needs to get there: it came to {:.1f}°, {:.1f}° short "
                               "(the horn model's prediction)",
                               m.goal, m.nearest, std::fabs(m.goal - m.nearest));
        push(v);
      };
      fan_.add(*tally_);
      fan_.add(*follow_);
      horn_.emplace(*spec_.servo, ts_, fan_);
    }
    delay_lo_ = ts_.floor_ticks(std::max<Femtos>(0, d_.return_delay - d_.return_tolerance));
    delay_hi_ = ts_.ceil_ticks(d_.return_delay + d_.return_tolerance);
    window_ = ts_.ceil_ticks(window_fs_);
    burst_ = static_cast<Tick>(std::ceil(160e15 / d_.baud / static_cast<double>(ts_.fs_per_tick)));  // 16 byte times
    if (also_) also_->on_start(c);
  }
  void states_known(bool k) { states_known_ = k; }
  void window(Femtos w) { window_fs_ = w; }

  // A byte with a low stop bit soon after an instruction: an answer came,
  // garbled (the collision rule has it), so it is not a missing status.
  void on_byte(const UartByte& b) override {
    if (also_) also_->on_byte(b);
    if (!first_line_) {
      first_line_ = b.line;
      first_at_ = b.start;
    }
    // a line each side: a byte on one while the other is mid-byte is two drivers at once
    const auto lane = static_cast<std::size_t>(b.lane & 1);
    const auto& other = sent_[1 - lane];
    const bool overlap = other && b.start < other->second && other->first < b.end;
    sent_[lane] = std::pair{b.start, b.end};
    if (overlap && (!last_bad_ || b.start - *last_bad_ > burst_))
      add(SerialRule::collision, std::min(b.start, other->first), b.line, state_,
          "the controller's and the servo's lines sent at once (overlapping bytes)");
    if (overlap) last_bad_ = std::max(b.end, other->second);
    if (b.framing_error) {  // one collision a burst of bad bytes, however many bytes it spoils
      if (!last_bad_ || b.start - *last_bad_ > burst_) add(SerialRule::collision, b.start, b.line, state_,
          "a byte's stop bit was low: two drivers on the line at once (or the wrong baud: see rule baud)");
      last_bad_ = b.end;
    }
    if (asked_ && b.framing_error && b.start >= asked_->at && b.start - asked_->at <= window_) asked_->garbled = true;
  }

  void on_state(Tick t, int state) override {
    if (state > 12 && !bad_state_) bad_state_ = std::pair{state, t};
    if (state != state_) {
      state_ = state;
      state_since_ = t;
    }
    if (also_) also_->on_state(t, state);
  }

  void on_packet(const dxl::Packet& p, int state) override {
    if (also_) also_->on_packet(p, state);
    using P = dxl::Packet::Problem;
    if (p.problem == P::checksum) add(SerialRule::checksum, p.start, p.line, state, p.why);
    if (p.problem == P::truncated || p.problem == P::malformed) add(SerialRule::malformed, p.start, p.line, state, p.why);
    // a garbled packet's bytes were counted by on_byte, as the collision they show
    const bool ours = p.id == d_.id;
    if (!p.status && ours && p.problem == P::checksum && p.code == dxl::write)
      update(p.end, p.line, state);  // the controller kept its time; the servo ignored the packet (rule checksum)
    if (p.status) {
      if (!ours) return;
      ++r_.statuses;
      if (asked_) {
        const Tick delay = p.start - asked_->at;
        r_.response.add(delay);
        if (r_.checked[idx(SerialRule::status_delay)] && (delay > delay_hi_ || delay < delay_lo_)) {
          SerialViolation v = base(SerialRule::status_delay, asked_->at, asked_->line, asked_->state);
          v.measured_ticks = delay;
          v.relation = delay > delay_hi_ ? '>' : '<';
          v.limit_fs = delay > delay_hi_ ? d_.return_delay + d_.return_tolerance
                                         : std::max<Femtos>(0, d_.return_delay - d_.return_tolerance);
          v.detail = "the status after this instruction";
          push(v);
        }
        asked_.reset();
      }
      return;
    }
    if (!ours && p.id != dxl::kBroadcast) {
      ++r_.other_ids;
      return;
    }
    ++r_.instructions;
    if (p.ok() && ours) {
      missing();  // an instruction before the answer to the last: that answer never came
      asked_ = Asked{p.end, p.line, state, false};
    }
  }

  void on_present(const dxl::GoalWrite& g, int state) override {
    if (also_) also_->on_present(g, state);
    if (g.id != d_.id) return;
    ++r_.presents;
    if (spec_.has_end_dwell) dwell(present_run_, g, state);
  }

  void on_goal(const dxl::GoalWrite& g, int state) override {
    if (also_) also_->on_goal(g, state);
    if (g.id != d_.id && g.id != dxl::kBroadcast) return;
    ++r_.goals;
    if (!r_.goal_runs.empty() && r_.goal_runs.back().position == g.position) ++r_.goal_runs.back().writes;
    else if (r_.goal_runs.size() < SerialResult::kGoalRuns) r_.goal_runs.push_back({g.position, 1});
    else r_.goal_runs_cut = true;
    if (r_.min_goal < 0 || g.position < r_.min_goal) r_.min_goal = g.position;
    if (g.position > r_.max_goal) r_.max_goal = g.position;
    if (g.position < d_.cw_limit || g.position > d_.ccw_limit) {
      SerialViolation v = base(SerialRule::goal_limit, g.at, g.line, state);
      v.measured = g.position;
      v.relation = g.position < d_.cw_limit ? '<' : '>';
      v.limit = g.position < d_.cw_limit ? d_.cw_limit : d_.ccw_limit;
      v.detail = "goal position (units)";
      push(v);
    }
    update(g.at, g.line, state);
    judge_state(g, state);
    if (horn_) {
      const StateSpec* ss = state > 0 ? spec_.state(state) : nullptr;
      follow_->set_state(state, states_known_ ? state_since_ : HornFollow::kNoSince,
                         ss ? std::optional<double>(ss->angle_deg.value_or(d_.positions.degrees(ss->position))) : std::nullopt);
      horn_->command(g.at, d_.positions.degrees(g.position));
    }
    if (spec_.has_end_dwell) dwell(goal_run_, g, state);
  }

  // A goal write to the servo at `at`: the controller's update period.
  void update(Tick at, std::uint32_t line, int state) {
    if (last_goal_) {
      const Tick dt = at - *last_goal_;
      r_.update.add(dt);
      if (d_.has_gap && dt > ts_.floor_ticks(d_.max_gap)) {
        SerialViolation v = base(SerialRule::update_gap, *last_goal_, last_line_, state);
        v.measured_ticks = dt;
        v.limit_fs = d_.max_gap;
        push(v);
      } else if (d_.has_update && (dt < ts_.ceil_ticks(d_.update_min) || dt > ts_.floor_ticks(d_.update_max))) {
        SerialViolation v = base(SerialRule::update_period, *last_goal_, last_line_, state);
        v.measured_ticks = dt;
        v.relation = dt < ts_.ceil_ticks(d_.update_min) ? '<' : '>';
        v.limit_fs = v.relation == '<' ? d_.update_min : d_.update_max;
        push(v);
      }
    }
    last_goal_ = at;
    last_line_ = line;
  }

  void end(Tick end) {
    missing(end);
    if (horn_) {
      horn_->finish(end);
      tally_->finish(*horn_, end);
      r_.horn = tally_->figures();
      r_.horn_settling = follow_->settling;
      r_.horn_unsettled = follow_->overtaken;
    }
    for (Run* run : {&goal_run_, &present_run_})
      if (run->end != 0) close_run(*run, end);
    if (r_.goals < d_.min_goals) {
      SerialViolation v = base(SerialRule::signal, r_.capture.start, 0, -1);
      v.measured = static_cast<double>(r_.goals);
      v.relation = '<';
      v.limit = static_cast<double>(d_.min_goals);
      v.detail = fmt::format("goal-position writes to ID {}", d_.id);
      if (r_.other_ids)
        v.detail += fmt::format(" ({} packets to other IDs: is [dynamixel].id right?)", r_.other_ids);
      else if (r_.capture.bytes == 0)
        v.detail += " (no byte decoded: is this the data line, and the baud right?)";
      push(v);
    }
    // no answer in the whole capture: say what that may mean
    if (r_.statuses == 0 && r_.counts[idx(SerialRule::status_delay)] > 0)
      for (auto& v : r_.kept)
        if (v.rule == SerialRule::status_delay) {
          v.detail += " (no status packet in the whole capture: a probe on the controller's TX alone? `status = false` "
                      "says the servo is not to answer)";
          break;
        }
    if (bad_state_)
      r_.doubts.push_back(fmt::format("states: the state signal held {} at {} s, which is no Para-analyzer state (1..12; "
                                      "other pins of the port in use?): goals written then were not judged by state",
                                      bad_state_->first, ts_.seconds(bad_state_->second)));
    // one goal has no period: say so rather than pass it
    for (auto rule : {SerialRule::update_period, SerialRule::update_gap})
      if (r_.checked[idx(rule)] && r_.update.count() == 0 && r_.goals > 0) {
        r_.checked[idx(rule)] = false;
        r_.not_judged[idx(rule)] = "a single goal write: no update period to measure";
      }
    // states asked for, none seen: the per-state rule has judged nothing
    if (r_.checked[idx(SerialRule::state_position)]) {
      std::uint64_t judged = 0;
      for (const auto& f : r_.states) judged += f.goals;
      if (judged == 0 && r_.goals > 0) {
        r_.checked[idx(SerialRule::state_position)] = false;
        r_.not_judged[idx(SerialRule::state_position)] =
            "no goal was written in a state the spec defines, after its latency window";
        r_.doubts.push_back("states: the state signal never held a state of the spec (1..12) while goals were written: "
                            "no state's goal position could be checked");
      }
    }
    const auto& c = r_.capture;
    if (r_.checked[idx(SerialRule::baud)]) {
      if (c.timing.bytes == 0) {
        r_.checked[idx(SerialRule::baud)] = false;
        r_.not_judged[idx(SerialRule::baud)] = "no byte with an edge after its start bit: no bit time to measure";
      } else {
        const double ratio = d_.baud / c.measured_baud();  // measured bit time over the spec's
        if (std::fabs(ratio - 1) > d_.baud_tolerance) {
          SerialViolation v = base(SerialRule::baud, first_at_, first_line_.value_or(0), -1);
          v.measured = c.measured_baud();
          v.limit = d_.baud;
          v.relation = ratio > 1 ? '<' : '>';
          v.detail = fmt::format("{:+.2f} % off the spec's baud, beyond ±{:g} %", (1 / ratio - 1) * 100,
                                 d_.baud_tolerance * 100);
          push(v);
        }
      }
    }
  }

 private:
  struct Asked {
    Tick at;
    std::uint32_t line;
    int state;
    bool garbled = false;
  };
  static std::size_t idx(SerialRule r) { return static_cast<std::size_t>(r); }
  SerialViolation base(SerialRule rule, Tick at, std::uint32_t line, int state) const {
    SerialViolation v;
    v.rule = rule;
    v.at = at;
    v.line = line;
    v.state = state;
    return v;
  }
  void add(SerialRule rule, Tick at, std::uint32_t line, int state, const std::string& detail) {
    SerialViolation v = base(rule, at, line, state);
    v.detail = detail;
    push(v);
  }
  void push(const SerialViolation& v) {
    if (!r_.checked[idx(v.rule)]) return;
    const auto n = r_.counts[idx(v.rule)]++;
    if (v.state >= 0 && v.state <= 12) ++r_.states[static_cast<std::size_t>(v.state)].violations;
    if (cap_ == 0 || n < cap_) r_.kept.push_back(v);
  }
  // The instruction awaiting its status got none: judged once the window
  // has passed (`now`), or at the next instruction.
  void missing(Tick now = -1) {
    if (!asked_ || !r_.checked[idx(SerialRule::status_delay)] || asked_->garbled) {
      asked_.reset();
      return;
    }
    if (now >= 0 && now - asked_->at <= delay_hi_) {  // the capture ends before the answer was due
      asked_.reset();
      return;
    }
    SerialViolation v = base(SerialRule::status_delay, asked_->at, asked_->line, asked_->state);
    v.detail = "no status came after this instruction";
    push(v);
    asked_.reset();
  }
  void judge_state(const dxl::GoalWrite& g, int state) {
    if (state < 0 || state > 12) return;
    auto& f = r_.states[static_cast<std::size_t>(state)];
    const StateSpec* ss = spec_.state(state);
    if (!ss || g.at - state_since_ < latency_) {  // the new state's goal may still be on its way
      if (ss) ++f.settling;
      return;
    }
    ++f.goals;
    if (f.min < 0 || g.position < f.min) f.min = g.position;
    if (g.position > f.max) f.max = g.position;
    if (std::abs(g.position - ss->position) > ss->position_tolerance) {
      SerialViolation v = base(SerialRule::state_position, g.at, g.line, state);
      v.measured = g.position;
      v.limit = ss->position;
      v.relation = g.position > ss->position ? '>' : '<';
      v.detail = fmt::format("goal position (units); state {} commands {}{}", state, ss->position,
                             ss->position_tolerance ? fmt::format(" ± {}", ss->position_tolerance) : "");
      push(v);
    }
  }
  // A run of positions within an end zone: of the goals written, and of
  // the positions the servo reported (when the controller READs them).
  struct Run {
    const char* what;
    int end = 0;  // -1 CW, +1 CCW, 0 none
    Tick start = 0;
    std::uint32_t line = 0;
    int state = -1;
  };
  void dwell(Run& run, const dxl::GoalWrite& g, int state) {
    const int end = g.position <= d_.cw_limit + zone_ ? -1 : g.position >= d_.ccw_limit - zone_ ? 1 : 0;
    if (end == run.end) return;
    if (run.end != 0) close_run(run, g.at);
    run.end = end;
    run.start = g.at;
    run.line = g.line;
    run.state = state;
  }
  void close_run(Run& run, Tick until) {
    const Tick held = until - run.start;
    if (held > dwell_) {
      SerialViolation v = base(SerialRule::end_dwell, run.start, run.line, run.state);
      v.measured_ticks = held;
      v.limit_fs = spec_.max_dwell;
      v.detail = fmt::format("{} held at the {} limit", run.what, run.end < 0 ? "CW" : "CCW");
      push(v);
    }
    run.end = 0;
  }

  const Spec& spec_;
  const DynamixelSpec& d_;
  SerialResult& r_;
  std::size_t cap_;
  SerialListener* also_;
  Timescale ts_;
  bool states_known_ = false;
  int state_ = -1;
  Tick state_since_ = 0, latency_ = 0, delay_lo_ = 0, delay_hi_ = 0, dwell_ = 0, window_ = 0;
  Femtos window_fs_ = 0;
  Tick burst_ = 0;
  std::optional<Tick> last_bad_;
  std::array<std::optional<std::pair<Tick, Tick>>, 2> sent_;  // each line's last byte
  std::optional<std::uint32_t> first_line_;
  Tick first_at_ = 0;
  std::optional<Asked> asked_;
  std::optional<std::pair<int, Tick>> bad_state_;  // the first state value above 12, and when
  std::optional<Tick> last_goal_;
  std::uint32_t last_line_ = 0;
  int zone_ = 0;
  Run goal_run_{"the goal"}, present_run_{"the present position (as the servo reported it)"};
  // with [servo]: the horn model and what it is told
  HornFanout fan_;
  std::optional<HornTally> tally_;
  std::optional<HornFollow> follow_;
  std::optional<HornModel> horn_;
};

}  // namespace

SerialResult check_serial(const std::string& file, SerialOptions options, const Spec& spec, std::size_t max_violations,
                          SerialListener* also, const World* world) {
  if (!spec.dynamixel) throw InputError({spec.path, 0, 0}, "the spec has no [dynamixel] table: it describes a PWM servo");
  if (options.baud <= 0) options.baud = spec.dynamixel->baud;
  // a status may come as late as the tolerance allows and still be seen as one
  options.response_window = std::max<Femtos>(options.response_window,
                                             2 * (spec.dynamixel->return_delay + spec.dynamixel->return_tolerance));
  SerialResult r;
  SerialChecker checker(spec, r, max_violations, also);
  checker.states_known(!options.state_signal.empty());
  checker.window(options.response_window);
  if (!options.state_signal.empty()) r.state_source = "signal " + options.state_signal;
  r.capture = read_serial(file, options, checker);
  checker.end(r.capture.end);
  r.doubts.insert(r.doubts.end(), r.capture.doubts.begin(), r.capture.doubts.end());
  if (world) {
    FileResult t;
    t.file = r.capture.file;
    t.timescale = r.capture.timescale;
    t.resolution = r.capture.resolution;
    t.start = r.capture.start, t.end = r.capture.end;
    t.violations = ViolationLog(max_violations);
    AnalysisOptions o;
    o.world = world;
    o.spec = &spec;
    o.format = options.format;
    o.state_signal = options.state_signal;
    judge_displacement(t, file, o);
    for (const auto& d : t.doubts) r.doubts.push_back("track: " + d.reason);
    r.track = std::move(t);
  }
  return r;
}

}  // namespace servoscope
