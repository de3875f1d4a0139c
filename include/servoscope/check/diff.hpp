// Did this change move the timing? Two runs of the same firmware — two
// captures, or the JSON `check` wrote for them — compared figure by figure:
// per signal, and per Para-analyzer state when the states are known, the
// shift of the mean, shortest and longest width, the change of the period's
// jitter, and violations that appeared or vanished. The spec's [regression]
// table says how far a figure may move (spec.hpp).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "servoscope/base/time.hpp"
#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"

namespace servoscope {

// What a diff compares of one signal of one run, in femtoseconds.
struct RunFigures {
  std::string file, signal;
  std::uint64_t pulses = 0;
  std::optional<Femtos> width_mean, width_min, width_max;  // nullopt: no pulse
  std::optional<Femtos> period_jitter;                     // the period's standard deviation
  std::optional<Femtos> period_mean;
  std::array<std::uint64_t, kRuleCount> violations{};
  bool states_known = false;
  struct State {
    int id = 0;
    std::uint64_t judged = 0;
    std::optional<Femtos> mean, min, max;
    std::uint64_t violations = 0;
  };
  std::vector<State> states;  // the states seen, by id
  std::vector<std::string> doubts;  // "figure: why" for each doubt of the run's evidence (check's uncertain)
};

RunFigures run_figures(const FileResult& r);

// The figures of every signal in `check --json` output (docs/schema/
// results.schema.json): one object or an array. Throws InputError at the
// offending line for anything else, and for an entry that records an error.
std::vector<RunFigures> parse_run_json(const std::string& text, const std::string& path);
std::vector<RunFigures> load_run_json(const std::string& path);

struct FigureChange {
  std::string scope;   // "signal", or "state 5 QV→⊤"
  std::string figure;  // "mean width", "shortest width", "longest width", "period jitter", "pulses", "seen"
  std::optional<Femtos> base, now;  // a figure a run does not have is nullopt
  Femtos limit = 0;    // the largest allowed |shift| (jitter: increase); 0 with judged false
  bool judged = false, regression = false;
  std::string note;    // why it is not judged, or what the regression is
};

struct SignalDiff {
  std::string signal, base_file, new_file;
  std::vector<FigureChange> changes;
  std::array<std::int64_t, kRuleCount> violation_change{};  // new − base, per rule
  bool regression = false;
  // Why no "no regression" can be said: a run without a pulse, or a run
  // whose evidence check doubted. Either makes the diff's verdict uncertain.
  std::vector<std::string> cannot_tell;
  bool uncertain() const { return !cannot_tell.empty(); }
};

// Judges `now` against `base` with the limits of `limits` ([regression]).
// Two runs that hold no pulse, or whose evidence is in doubt, cannot show
// that nothing moved: the diff then says it cannot tell, and why.
// With states known in both runs, widths are judged per state (a moved
// table entry is that state's regression, not the signal's); the period's
// jitter and new violations always count.
SignalDiff diff_runs(const RunFigures& base, const RunFigures& now, const Spec& limits);

}  // namespace servoscope
