#include "servoscope/check/analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "servoscope/read/formats.hpp"
#include "servoscope/check/register_check.hpp"
#include "servoscope/read/sensor_log.hpp"
#include "servoscope/read/signal_select.hpp"

namespace servoscope {
namespace {

// A time-ordered source of state changes beside the capture (a state log or
// a sensor log), read as far as the capture has got.
class StateFeed {
 public:
  virtual ~StateFeed() = default;
  // Applies every change at or before capture tick t to the tracker.
  virtual void advance(Tick t, const Timescale& ts, StateTracker& tracker) = 0;
};

class StateLogFeed final : public StateFeed {
 public:
  explicit StateLogFeed(const std::string& path) : log_(path) {
    if (log_.columns().size() < 2) throw InputError({path, 1, 0}, "a state log needs two columns: time_s,state");
  }
  void advance(Tick t, const Timescale& ts, StateTracker& tr) override {
    while (true) {
      if (!have_) {
        if (!log_.next(f_)) return;
        time_ = log_.time_of(f_[0], 0);
        const double v = log_.number_of(f_[1], 1);
        if (v < 0 || v > 12 || v != static_cast<int>(v)) log_.fail(1, fmt::format("state {} is not 0..12", f_[1]));
        if (time_ < last_) log_.fail(0, "time goes backwards");
        last_ = time_;
        state_ = static_cast<int>(v);
        have_ = true;
      }
      const Tick at = ts.floor_ticks(time_);
      if (at > t) return;
      tr.change(at, state_);
      have_ = false;
    }
  }

 private:
  CsvLog log_;
  std::vector<std::string_view> f_;
  bool have_ = false;
  Femtos time_ = 0, last_ = 0;
  int state_ = 0;
};

class SensorFeed final : public StateFeed {
 public:
  SensorFeed(const std::string& path, const Spec& spec) : log_(path, spec.evidence), spec_(spec) {}
  void advance(Tick t, const Timescale& ts, StateTracker& tr) override {
    while (true) {
      if (!have_) {
        if (!log_.next(row_)) return;
        have_ = true;
      }
      const Tick at = ts.floor_ticks(row_.time);
      if (at > t) return;
      tr.change(at, para::state_of(row_.mu, row_.lambda, spec_.control, spec_.chain));
      have_ = false;
    }
  }

 private:
  SensorLog log_;
  const Spec& spec_;
  EvidenceRow row_;
  bool have_ = false;
};

class Pipeline final : public CaptureSink, public PulseSink {
 public:
  Pipeline(const std::string& file, const AnalysisOptions& o, FileResult& r)
      : file_(file), opt_(o), r_(r), detector_(o.polarity, *this) {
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

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    ts_ = h.timescale;
    r_.timescale = h.timescale;
    r_.resolution = std::max(r_.resolution, h.timescale.fs_per_tick);
    SignalChoice c = select_signal(h, file_, opt_.signal);
    r_.signal = c.display;
    std::vector<Probe> probes{c.probe};
    if (!opt_.state_signal.empty()) {
      std::vector<std::string_view> parts;
      std::string_view rest = opt_.state_signal;
      for (auto comma = rest.find(','); ; comma = rest.find(',')) {
        parts.push_back(rest.substr(0, comma));
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
      }
      for (auto part : parts)
        probes.push_back(parts.size() == 1 ? select_value(h, file_, part).probe : select_signal(h, file_, part).probe);
      state_bits_.assign(parts.size(), Value{});
    }
    reg_first_ = probes.size();
    if (opt_.registers && opt_.spec)
      for (auto& v : h.vars)
        if (auto reg = timer1_register(v.name); reg && v.width == 8 && !v.is_real &&
            std::none_of(reg_of_.begin(), reg_of_.end(), [&](auto& x) { return x.first == v.signal; })) {
          probes.push_back({v.signal, -1});
          reg_of_.emplace_back(v.signal, *reg);
        }
    const bool has_regs = std::any_of(reg_of_.begin(), reg_of_.end(), [](auto& x) { return x.second == T1Reg::ocr1al; }) &&
                          std::any_of(reg_of_.begin(), reg_of_.end(), [](auto& x) { return x.second == T1Reg::tccr1b; });
    if (!has_regs) {
      probes.resize(reg_first_);
      reg_of_.clear();
    }
    if (opt_.spec) {
      checker_.emplace(*opt_.spec, h.timescale, r_.violations);
      for (std::size_t i = 0; i < kBaseRules; ++i) r_.checked[i] = checker_->enabled(static_cast<Rule>(i));
      if (!r_.state_source.empty()) {
        states_.emplace(*opt_.spec, h.timescale, r_.violations);
        r_.checked[static_cast<std::size_t>(Rule::state_width)] = true;
        r_.checked[static_cast<std::size_t>(Rule::state_latency)] = !opt_.infer_states;
        r_.checked[static_cast<std::size_t>(Rule::para_state)] = expected_feed_ != nullptr;
      }
      r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = !reg_of_.empty();
      if (!reg_of_.empty()) registers_.emplace(h.timescale, opt_.clock_hz, r_.violations);
    }
    if (opt_.listener) opt_.listener->on_start(r_.signal, h.timescale);
    return probes;
  }

  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    if (probe >= reg_first_) {
      if (v.known && registers_) registers_->write(t, reg_of_[probe - reg_first_].second, static_cast<std::uint8_t>(v.bits));
      return;
    }
    if (probe > 0) return state_value(probe - 1, t, v, line);
    advance(t);
    detector_.level(t, v, line);
  }

  void on_start(Tick start) override {
    if (checker_) checker_->begin(start);
  }

  void on_resolution(Femtos res) override { r_.resolution = std::max(res, ts_.fs_per_tick); }

  void on_levels(std::size_t probe, const AnalogLevels& l) override {
    if (probe == 0) r_.levels = l;
  }

  void on_edge_metrics(std::size_t probe, const EdgeMetrics& m) override {
    if (probe != 0) return;
    if (m.transition >= 0) (m.rising ? r_.rise_time : r_.fall_time).add(m.transition);
    r_.overshoot_max = std::max(r_.overshoot_max, m.overshoot);
    r_.overshoot_sum += m.overshoot;
    ++r_.overshoot_n;
  }

  void on_end(Tick start, Tick end) override {
    r_.start = start;
    r_.end = end;
    advance(end);
    detector_.finish();
    if (checker_) checker_->end(end);
    if (states_) states_->end(end);
    if (registers_) r_.register_artefacts = registers_->artefacts();
    r_.state_widths = states_ ? states_->widths() : r_.state_widths;
  }

  void on_pulse(const Pulse& p) override {
    r_.width.add(p.width());
    if (p.period >= 0) r_.period.add(p.period);
    if (checker_) {
      const StateTracker* logged = has_logged() ? &logged_ : nullptr;
      if (logged) checker_->set_state(logged->at(p.rise));
      checker_->on_pulse(p);
      if (states_) {
        const int counted = states_->on_pulse(p, logged, expected_feed_ ? &expected_ : nullptr);
        if (opt_.listener) opt_.listener->on_state(counted);
      }
      if (registers_) registers_->on_pulse(p, logged ? logged->at(p.rise) : -1);
      logged_.forget_before(p.rise);
      expected_.forget_before(p.rise);
    }
    if (opt_.listener) opt_.listener->on_pulse(p);
  }

 private:
  bool has_logged() const { return !opt_.state_signal.empty() || logged_feed_ != nullptr; }

  void advance(Tick t) {
    if (logged_feed_) logged_feed_->advance(t, ts_, logged_);
    if (expected_feed_) expected_feed_->advance(t, ts_, expected_);
  }

  // A change of the state signal (or of one bit of a group of signals).
  void state_value(std::size_t part, Tick t, Value v, std::uint32_t line) {
    state_bits_[part] = v;
    std::uint64_t state = 0;
    bool known = true;
    if (state_bits_.size() == 1) {
      state = v.bits;
      known = v.known;
    } else {
      for (std::size_t i = 0; i < state_bits_.size(); ++i) {
        state |= (state_bits_[i].bits & 1u) << i;
        known = known && state_bits_[i].known;
      }
    }
    if (!known) state = 0;  // x: no decision yet
    if (state > 12)
      throw InputError({file_, line, 0}, fmt::format("state signal {} holds {}: Para-analyzer states are 0..12",
                                                     opt_.state_signal, state));
    advance(t);
    logged_.change(t, static_cast<int>(state));
  }

  const std::string& file_;
  const AnalysisOptions& opt_;
  FileResult& r_;
  Timescale ts_;
  PulseDetector detector_;
  std::optional<Checker> checker_;
  std::optional<StateChecker> states_;
  std::unique_ptr<StateFeed> logged_feed_, expected_feed_;
  StateTracker logged_, expected_;
  std::vector<Value> state_bits_;
  std::size_t reg_first_ = SIZE_MAX;                    // first register probe
  std::vector<std::pair<std::uint32_t, T1Reg>> reg_of_;  // register probes: signal, register
  std::optional<RegisterCheck> registers_;
};

}  // namespace

FileResult analyse(const std::string& file, const AnalysisOptions& options) {
  FileResult r;
  r.file = file;
  r.violations = ViolationLog(options.max_violations);
  Pipeline p(file, options, r);
  r.format = read_capture(file, options.format, p, r.warnings, options.analog);
  return r;
}

}  // namespace servoscope
