// Internal to the pipeline: where the Para-analyzer state of each pulse
// comes from — a signal of the capture (a vector, a bit, or 1-bit signals put
// together, state_bits.hpp), a state log, a sensor log run through the
// Para-analyzer (state_feeds.hpp), or widths classified by the spec — and,
// with a sensor log beside another source, the state the Para-analyzer
// expects (para-state). The pipeline asks it for the state in force at each
// pulse and leaves the rest here.
#pragma once
#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "servoscope/check/analysis.hpp"
#include "servoscope/read/signal_select.hpp"
#include "state_bits.hpp"
#include "state_feeds.hpp"

namespace servoscope {

class StateSources {
 public:
  // Checks that at most one source is given and that the spec has states;
  // names the source in r.state_source.
  StateSources(const std::string& file, const AnalysisOptions& o, FileResult& r) : opt_(o), r_(r) {
    const int sources = !o.state_signal.empty() + !o.states_log.empty() + o.infer_states;
    if (sources > 1) throw InputError({file, 0, 0}, "give one state source: --state-signal, --states or --infer-states");
    if ((sources || !o.sensors_log.empty()) && (!o.spec || o.spec->states.empty()))
      throw InputError({o.spec ? o.spec->path : file, 0, 0}, "checking states needs a spec with [[state]] entries");
    if (!o.states_log.empty()) logged_feed_ = std::make_unique<StateLogFeed>(o.states_log);
    if (!o.sensors_log.empty()) {
      // with another source the sensors give the expected state; alone, the state
      auto feed = std::make_unique<SensorFeed>(o.sensors_log, *o.spec);
      if (sources) expected_feed_ = std::move(feed);
      else logged_feed_ = std::move(feed);
    }
    if (!o.state_signal.empty()) r_.state_source = "signal " + o.state_signal;
    else if (!o.states_log.empty()) r_.state_source = "log " + o.states_log;
    else if (o.infer_states) r_.state_source = "inferred from widths";
    else if (!o.sensors_log.empty()) r_.state_source = "Para-analyzer on " + o.sensors_log;
  }

  bool known() const { return !r_.state_source.empty(); }   // some source gives states
  bool expected_known() const { return expected_feed_ != nullptr; }  // para-state can be judged

  // The state signal's probes (its parts, LSB first), appended to `probes`.
  void add_probes(const CaptureHeader& h, const std::string& file, std::vector<Probe>& probes) {
    if (opt_.state_signal.empty()) return;
    const auto parts = StateBits::parts(opt_.state_signal);
    for (auto part : parts)
      probes.push_back(parts.size() == 1 ? select_value(h, file, part).probe : select_signal(h, file, part).probe);
    bits_ = StateBits(parts.size());
  }

  // A change of the state signal's part `part`. The parts that change at
  // one instant are one change: the state is taken once the instant's
  // values are all in (four GPIOs written by one store reach a VCD as four
  // changes at one time stamp; taken one by one they showed states that
  // never were).
  void value(std::size_t part, Tick t, Value v, std::uint32_t line, Timescale ts) {
    if (pending_ && t != pending_t_) commit(ts);
    pending_state_ = bits_.set(part, v);
    pending_t_ = t;
    pending_line_ = line;
    pending_ = true;
  }

  // The logs' changes up to capture tick t (and the state signal's, of the
  // instants before and at t).
  void advance(Tick t, Timescale ts) {
    if (pending_ && t >= pending_t_) commit(ts);
    advance_logs(t, ts);
  }

 private:
  void commit(Timescale ts) {
    pending_ = false;
    std::uint64_t state = pending_state_;
    if (state > 12) {
      // not a Para-analyzer state (other pins of the port in use?): the
      // pulses under it are counted in state 0, no decision, and said so
      if (bad_states_++ == 0) bad_state_ = {state, pending_line_};
      state = 0;
    }
    advance_logs(pending_t_, ts);
    logged_.change(pending_t_, static_cast<int>(state));
  }
  void advance_logs(Tick t, Timescale ts) {
    if (logged_feed_) logged_feed_->advance(t, ts, logged_);
    if (expected_feed_) expected_feed_->advance(t, ts, expected_);
  }

 public:

  // The state the capture or a log gives, and the one the Para-analyzer
  // expects; null where there is none.
  const StateTracker* logged() const { return !opt_.state_signal.empty() || logged_feed_ ? &logged_ : nullptr; }
  const StateTracker* expected() const { return expected_feed_ ? &expected_ : nullptr; }
  void forget_before(Tick t) {
    logged_.forget_before(t);
    expected_.forget_before(t);
  }

  // A state signal that held values above 12: a warning and a doubt.
  void judge(const std::string& file) const {
    if (!bad_states_) return;
    const std::string& s = opt_.state_signal;
    const std::string why = fmt::format(
        "the state signal {} holds {} here ({} change{} to values above 12 in all): not a Para-analyzer state; those "
        "pulses are counted in state 0, no decision, and not judged against a state's window. Other pins of the "
        "port in use? Give the state's bits, LSB first: --state-signal '{}[0],{}[1],{}[2],{}[3]'",
        s, bad_state_.first, bad_states_, bad_states_ == 1 ? "" : "s", s, s, s, s);
    r_.warnings.add({file, bad_state_.second, 0}, why);
    r_.doubts.push_back({"states", why, bad_state_.second});
  }

 private:
  const AnalysisOptions& opt_;
  FileResult& r_;
  std::unique_ptr<StateFeed> logged_feed_, expected_feed_;
  StateTracker logged_, expected_;
  StateBits bits_;
  bool pending_ = false;  // the state signal changed at pending_t_, not yet taken
  Tick pending_t_ = 0;
  std::uint64_t pending_state_ = 0;
  std::uint32_t pending_line_ = 0;
  std::uint64_t bad_states_ = 0;                       // state values above 12
  std::pair<std::uint64_t, std::uint32_t> bad_state_;  // the first: value, line
};

}  // namespace servoscope
