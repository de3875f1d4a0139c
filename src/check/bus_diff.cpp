// Two runs of a Dynamixel bus, compared as diff compares pulses: what the
// firmware commands (the goal positions, per Para-analyzer state when both
// runs know the states) and when (the update period and its jitter), and
// violations that appeared or vanished. A goal position is an integer the
// firmware writes from its table: any change of it is a regression.
#include <fmt/format.h>

#include <cmath>

#include "servoscope/check/diff.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope {
namespace {

std::optional<Femtos> as_count(int v, bool have) { return have ? std::optional<Femtos>(v) : std::nullopt; }

}  // namespace

SignalDiff diff_buses(const SerialResult& base, const SerialResult& now, const Spec& limits) {
  SignalDiff d;
  d.signal = now.capture.signal;
  d.base_file = base.capture.file;
  d.new_file = now.capture.file;
  auto goal = [&](const std::string& scope, const char* figure, std::optional<Femtos> b, std::optional<Femtos> n) {
    FigureChange c{scope, figure, b, n, 0, b && n, false, "exact", true};
    if (!c.judged) c.note = "not in both runs";
    else if (*b != *n) {
      c.regression = true;
      c.note = fmt::format("moved {:+d} units ({:+.1f}°): the firmware commands another position", *n - *b,
                           dxl::degrees(static_cast<int>(*n - *b)));
    }
    d.changes.push_back(c);
  };
  // the whole run's extremes always (a state the spec does not list has
  // no figures of its own), each state's too when both runs know the states
  // (after the signal's figures)
  goal("signal", "lowest goal", as_count(base.min_goal, base.goals > 0), as_count(now.min_goal, now.goals > 0));
  goal("signal", "highest goal", as_count(base.max_goal, base.goals > 0), as_count(now.max_goal, now.goals > 0));
  // when: the update period's mean within the [regression] mean shift, its
  // jitter within the jitter increase, as a pulse train's
  auto fs = [](const SerialResult& r, double ticks) {
    return static_cast<Femtos>(std::llround(ticks * static_cast<double>(r.capture.timescale.fs_per_tick)));
  };
  const bool periods = base.update.count() && now.update.count();
  {
    FigureChange c{"signal", "update period", base.update.count() ? std::optional(fs(base, base.update.mean())) : std::nullopt,
                   now.update.count() ? std::optional(fs(now, now.update.mean())) : std::nullopt, limits.max_mean_shift,
                   periods, false, ""};
    if (!periods) c.note = "not in both runs";
    else if (std::llabs(*c.now - *c.base) > limits.max_mean_shift) {
      c.regression = true;
      c.note = fmt::format("moved {:+.3f} µs, more than ±{:g} µs", seconds_from_femtos(*c.now - *c.base) * 1e6,
                           seconds_from_femtos(limits.max_mean_shift) * 1e6);
    }
    d.changes.push_back(c);
  }
  {
    const bool both = base.update.count() > 1 && now.update.count() > 1;
    FigureChange c{"signal", "update jitter", base.update.count() > 1 ? std::optional(fs(base, base.update.stddev())) : std::nullopt,
                   now.update.count() > 1 ? std::optional(fs(now, now.update.stddev())) : std::nullopt,
                   limits.max_jitter_increase, both, false, ""};
    if (!both) c.note = "not in both runs";
    else if (*c.now - *c.base > limits.max_jitter_increase) {
      c.regression = true;
      c.note = fmt::format("grew {:+.3f} µs, more than {:g} µs", seconds_from_femtos(*c.now - *c.base) * 1e6,
                           seconds_from_femtos(limits.max_jitter_increase) * 1e6);
    }
    d.changes.push_back(c);
  }
  // the servo's answer is the servo's, not the firmware's: shown, not judged
  d.changes.push_back({"signal", "status delay",
                       base.response.count() ? std::optional(fs(base, base.response.mean())) : std::nullopt,
                       now.response.count() ? std::optional(fs(now, now.response.mean())) : std::nullopt, 0, false, false,
                       "the servo's answer"});
  d.changes.push_back({"signal", "goal writes", static_cast<Femtos>(base.goals), static_cast<Femtos>(now.goals), 0, false,
                       false, "a count", true});
  if (!base.state_source.empty() && !now.state_source.empty()) {
    for (int id = 0; id <= 12; ++id) {
      const auto& b = base.states[static_cast<std::size_t>(id)];
      const auto& n = now.states[static_cast<std::size_t>(id)];
      if (b.goals == 0 && n.goals == 0) continue;
      const std::string scope = fmt::format("state {} {}", id, para::state_symbol(id));
      if (b.goals == 0 || n.goals == 0) {
        // a state one run commands and the other does not: the firmware's behaviour changed
        FigureChange c{scope, "seen", static_cast<Femtos>(b.goals), static_cast<Femtos>(n.goals), 0, true, true, "", true};
        c.note = b.goals ? "judged in the base run, not in the new one" : "judged in the new run, not in the base one";
        d.changes.push_back(c);
        continue;
      }
      goal(scope, "lowest goal", b.min, n.min);
      goal(scope, "highest goal", b.max, n.max);
    }
  }
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    d.violation_change.emplace_back(serial_rule_name(static_cast<SerialRule>(i)),
                                    static_cast<std::int64_t>(now.counts[i]) - static_cast<std::int64_t>(base.counts[i]));
  for (const auto& c : d.changes) d.regression = d.regression || c.regression;
  for (const auto& [rule, v] : d.violation_change) d.regression = d.regression || v > 0;
  // what the evidence cannot show: no goal written, or a run check doubted
  for (int k = 0; k < 2; ++k) {
    const SerialResult& run = k == 0 ? base : now;
    const char* which = k == 0 ? "the base run" : "the new run";
    if (run.goals == 0) d.cannot_tell.push_back(fmt::format("{} has no goal write on {}: nothing to compare", which, run.capture.signal));
    for (const auto& why : run.doubts) d.cannot_tell.push_back(fmt::format("{} is uncertain: {}", which, why));
  }
  return d;
}

}  // namespace servoscope
