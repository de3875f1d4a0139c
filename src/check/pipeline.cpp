#include "servoscope/check/analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <functional>
#include <memory>
#include <optional>

#include "servoscope/read/formats.hpp"
#include "servoscope/check/register_check.hpp"
#include "servoscope/check/scan.hpp"
#include "servoscope/read/signal_select.hpp"
#include "register_signals.hpp"
#include "state_bits.hpp"
#include "state_feeds.hpp"

namespace servoscope {
namespace {

// The AVR timers' compare outputs: OC0A, OC1B, OC2, OC3C…
bool is_compare_output(std::string_view pin) {
  return pin.size() >= 3 && pin.size() <= 4 && (pin[0] == 'O' || pin[0] == 'o') && (pin[1] == 'C' || pin[1] == 'c') &&
         std::isdigit(static_cast<unsigned char>(pin[2])) &&
         (pin.size() == 3 || std::string_view("ABCabc").find(pin[3]) != std::string_view::npos);
}

// The usual AVR clocks: crystals and the internal RC oscillator.
constexpr double kClocks[] = {1e6, 2e6, 4e6, 8e6, 10e6, 12e6, 16e6, 20e6, 1.8432e6, 3.6864e6, 7.3728e6, 11.0592e6, 14.7456e6, 18.432e6};

std::string signal_name(const CaptureHeader& h, std::uint32_t signal) {
  for (const auto& v : h.vars)
    if (v.signal == signal) return v.name;
  return {};
}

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
    if (o.hooks) r_.violations.set_observer([this](const Violation& v) { opt_.hooks->on_violation(r_, v); });
  }
  ~Pipeline() override { r_.violations.set_observer({}); }
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // The read stopped before the input's end: what was read is judged up to
  // its last value, as if the capture ended there. False when not even the
  // header was read (nothing to judge).
  bool cut_short() {
    if (!header_seen_) return false;
    on_end(started_ ? start_ : last_t_, last_t_);
    return true;
  }

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    header_seen_ = true;
    r_.format = h.format;  // (the reader's id, once the read ends)
    ts_ = h.timescale;
    r_.timescale = h.timescale;
    r_.resolution = std::max(r_.resolution, h.timescale.fs_per_tick);
    SignalChoice c;
    bool from_capture = true;  // the signal judged is one of the capture's
    try {
      c = select_signal(h, file_, opt_.signal);
    } catch (const InputError&) {
      if (std::optional<SignalChoice> d = default_output(h)) {
        c = *d;
      } else if (opt_.chip_pin) {
        // the chip's pin needs no signal of the capture, only its registers
        from_capture = false;
        c.probe = {0, -1};
      } else {
        throw;
      }
    }
    std::vector<Probe> probes{c.probe};
    if (!opt_.state_signal.empty()) {
      const auto parts = StateBits::parts(opt_.state_signal);
      for (auto part : parts)
        probes.push_back(parts.size() == 1 ? select_value(h, file_, part).probe : select_signal(h, file_, part).probe);
      state_bits_ = StateBits(parts.size());
    }
    reg_first_ = probes.size();
    if ((opt_.registers && opt_.spec) || opt_.chip_pin) {
      const std::string name = from_capture ? signal_name(h, c.probe.signal) : std::string();
      const std::string why = judged_pin(h, name);
      if (opt_.chip_pin && !pin_)
        throw InputError({file_, 0, 0}, "the chip's pin cannot be rebuilt: " + why);
      if (!pin_ && !why.empty() && traces_timer_registers(h))
        r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = why;
    }
    r_.signal = from_capture ? c.display : pin_->name();
    if (pin_) r_.register_pin = pin_->name();
    if (opt_.chip_pin) {
      chip_.emplace(h.timescale, opt_.clock_hz, *pin_, [this](Tick t, int level) {
        advance(t);
        detector_.level(t, Value{static_cast<std::uint64_t>(level), true}, chip_line_);
      });
      r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] =
          "the pulses judged are the registers' own (the chip's pin, rebuilt from them)";
    }
    for (auto& [signal, reg] : reg_of_) probes.push_back({signal, -1});
    if (opt_.spec) {
      checker_.emplace(*opt_.spec, h.timescale, r_.violations);
      for (std::size_t i = 0; i < kBaseRules; ++i) r_.checked[i] = checker_->enabled(static_cast<Rule>(i));
      if (!r_.state_source.empty()) {
        states_.emplace(*opt_.spec, h.timescale, r_.violations);
        r_.checked[static_cast<std::size_t>(Rule::state_width)] = true;
        r_.checked[static_cast<std::size_t>(Rule::state_latency)] = !opt_.infer_states;
        r_.checked[static_cast<std::size_t>(Rule::para_state)] = expected_feed_ != nullptr;
      }
      r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = !reg_of_.empty() && !chip_;
      if (!reg_of_.empty() && !chip_) {
        auto traced = [&](TimerReg r) {
          return std::any_of(reg_of_.begin(), reg_of_.end(), [&](auto& x) { return x.second == r; });
        };
        registers_.emplace(h.timescale, opt_.clock_hz, *pin_, r_.violations, traced(TimerReg::icr_l) && traced(TimerReg::icr_h),
                           traced(TimerReg::ocr_a_l));
        r_.clock_hz = opt_.clock_hz;
        r_.clock_source = opt_.clock_source.empty() ? "the default" : opt_.clock_source;
      }
    }
    if (opt_.listener) opt_.listener->on_start(r_.signal, h.timescale);
    if (opt_.hooks) opt_.hooks->on_start(r_);
    return probes;
  }

  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    last_t_ = t;
    if (probe >= reg_first_) {
      const TimerReg reg = reg_of_[probe - reg_first_].second;
      if (v.known && registers_) registers_->write(t, reg, static_cast<std::uint8_t>(v.bits));
      if (v.known && chip_) {
        chip_line_ = line;
        chip_->write(t, reg, static_cast<std::uint8_t>(v.bits));
      }
      return;
    }
    if (chip_) {
      chip_->run_until(t);  // the chip's edges before this change come first
      if (probe == 0) return;  // the simulator's pin: not what is judged
    }
    if (probe > 0) return state_value(probe - 1, t, v, line);
    advance(t);
    detector_.level(t, v, line);
  }

  void on_start(Tick start) override {
    started_ = true;
    start_ = last_t_ = start;
    if (checker_) checker_->begin(start);
  }

  void on_resolution(Femtos res) override { r_.resolution = std::max(res, ts_.fs_per_tick); }

  TapWindow analog_tap(std::size_t probe) override { return probe == 0 ? opt_.tap : TapWindow{}; }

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

  void on_doubt(std::string_view figure, const std::string& reason, std::uint32_t line) override {
    r_.doubts.push_back({std::string(figure), reason, line});
  }

  void on_end(Tick start, Tick end) override {
    if (opt_.until >= 0) {
      // the file ends at its last change; the recording ran until `until`
      const Tick until = opt_.until / ts_.fs_per_tick;
      if (until >= end) end = until;
      else
        r_.warnings.add({file_, 0, 0}, fmt::format("the capture runs to {}, past --until {}: its own end is used",
                                                   format_instant(end, ts_, ts_.tick_seconds()),
                                                   format_instant(seconds_from_femtos(opt_.until), ts_.tick_seconds())));
    }
    r_.start = start;
    r_.end = end;
    if (chip_) {
      chip_->run_until(end);
      if (chip_->exhausted())
        r_.doubts.push_back({"chip", fmt::format("the chip's pin is rebuilt only part of the way: the Timer{} registers "
                                                 "toggle it more than {} times, no servo signal",
                                                 pin_->timer, TimerPin::kMaxChanges),
                             0});
    }
    advance(end);
    detector_.finish();
    if (checker_) checker_->end(end);
    if (states_) states_->end(end);
    if (registers_) {
      registers_->finish(end);
      r_.register_artefacts = registers_->artefacts();
      if (r_.violations.count(Rule::register_mismatch)) r_.register_cause = registers_->diagnosis();
      const std::string pin = pin_->name(), timer = fmt::format("Timer{}", pin_->timer), com = registers_->com_bits();
      const std::string control = register_name(pin_->timer, pin_->layout, TimerReg::ctrl_a);
      if (registers_->judged() == 0 && registers_->disconnected() > 0) {
        r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = false;
        r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = fmt::format(
            "{} is 00 or gives normal port operation ({}): {} is disconnected, so the pin is a port bit that software "
            "drives and the {} registers say nothing of it",
            com, registers_->control_written() ? fmt::format("as {} was written", control)
                                               : fmt::format("{} never written, its reset value", control),
            pin, timer);
      } else if (registers_->judged() == 0 && registers_->untraced_top() > 0) {
        r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = false;
        r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = fmt::format(
            "{} runs in a mode whose TOP is {}, and the capture does not trace it: {} cannot be rebuilt", timer,
            registers_->top_register(), pin);
      } else if (registers_->exhausted()) {
        const std::string why = fmt::format(
            "past {} the {} registers toggle {} more than {} times: no servo signal, and more than servoscope "
            "models", format_instant(registers_->exhausted_at(), ts_, ts_.tick_seconds()), timer, pin,
            TimerPin::kMaxChanges);
        if (registers_->judged() == 0) {
          r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = false;
          r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = why;
        } else {
          r_.warnings.add({file_, 0, 0}, "register-mismatch judged only in part: " + why);
        }
      } else if (const double k = registers_->width_ratio(); k > 0) {
        // every judged pulse off by one factor: the clock, not the firmware
        r_.clock_ratio = k;
        r_.warnings.add({file_, 0, 0}, clock_hint(k));
      } else if (registers_->disconnected() > 0) {
        r_.warnings.add({file_, 0, 0}, fmt::format("{} pulses while {} disconnected {} were not compared with the {} "
                                                   "registers", registers_->disconnected(), com, pin, timer));
      }
      if (registers_->judged() > 0 && registers_->untraced_top() > 0)
        r_.warnings.add({file_, 0, 0}, fmt::format("{} pulses in a mode whose TOP is {}, which the capture does not "
                                                   "trace, were not compared with the {} registers",
                                                   registers_->untraced_top(), registers_->top_register(), timer));
    }
    if (states_) {
      r_.state_widths = states_->widths();
      r_.state_settling = states_->settling();
    }
    judge_evidence();
  }

  void on_pulse(const Pulse& p) override {
    if (p.width() == 0 && zero_widths_++ == 0) zero_line_ = p.line;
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
  // The figures' soundness, said out loud (FileResult::Doubt).
  void judge_evidence() {
    if (zero_widths_)
      r_.warnings.add({file_, zero_line_, 0},
                      fmt::format("{} pulse{} of 0 s, the first here: rise and fall at the same instant (a glitch of the "
                                  "capture, or an edge finer than its timescale)",
                                  zero_widths_, zero_widths_ == 1 ? "" : "s"));
    if (bad_states_) {
      const std::string why = fmt::format(
          "the state signal {} holds {} here ({} change{} to values above 12 in all): not a Para-analyzer state; those "
          "pulses are counted in state 0, no decision, and not judged against a state's window. Other pins of the "
          "port in use? Give the state's bits, LSB first: --state-signal '{}[0],{}[1],{}[2],{}[3]'",
          opt_.state_signal, bad_state_.first, bad_states_, bad_states_ == 1 ? "" : "s", opt_.state_signal,
          opt_.state_signal, opt_.state_signal, opt_.state_signal);
      r_.warnings.add({file_, bad_state_.second, 0}, why);
      r_.doubts.push_back({"states", why, bad_state_.second});
    }
    if (r_.levels && !r_.levels->bimodal) {
      const std::string why = fmt::format(
          "the amplitude histogram has no two clear modes (separability {:.2f}, a clean pulse train gives above {:.2f}): "
          "a sine, a triangle, a slow edge or noise? widths taken at its reference are not a servo's pulses",
          r_.levels->separability, kBimodal);
      r_.warnings.add({file_, 0, 0}, why);
      r_.doubts.push_back({"levels", why, 0});
    }
    if (r_.width.count() && r_.width.mean() > 0) {
      const double slowest = std::max(r_.rise_time.count() ? r_.rise_time.mean() : 0.0,
                                      r_.fall_time.count() ? r_.fall_time.mean() : 0.0);
      if (slowest > kSlowEdge * r_.width.mean()) {
        const std::string why = fmt::format(
            "the edges are slow against the widths: a 10–90 % transition takes {:.0f} % of the mean width, so each "
            "width depends on where the reference sits (--mid)",
            100 * slowest / r_.width.mean());
        r_.warnings.add({file_, 0, 0}, why);
        r_.doubts.push_back({"edges", why, 0});
      }
    }
  }
  static constexpr double kSlowEdge = 0.2;  // a transition beyond 20 % of the width

  // No --signal and several 1-bit signals: when exactly one of them is named
  // for a compare output whose timer registers the capture traces (OC1A
  // beside OCR1AL/H and TCCR1A/B), that is the servo pin — chosen, and said so.
  std::optional<SignalChoice> default_output(const CaptureHeader& h) {
    if (!opt_.signal.empty()) return std::nullopt;
    std::optional<std::string> path;
    std::optional<CompareOutput> pin;
    std::size_t one_bit = 0;
    for (const auto& v : h.vars) {
      if (v.width != 1 || v.is_real) continue;
      ++one_bit;
      const std::optional<CompareOutput> out = compare_output(v.name);
      if (!out || !timer_signals(h, *out).missing.empty()) continue;
      if (path && *path != v.path) return std::nullopt;  // two of them: not for servoscope to pick
      path = v.path;
      pin = out;
    }
    if (!path) return std::nullopt;
    SignalChoice c = select_signal(h, file_, *path);
    r_.warnings.add({file_, 0, 0}, fmt::format("{} of the {} 1-bit signals chosen: the compare output the traced "
                                               "Timer{} registers drive (--signal chooses another)",
                                               c.display, one_bit, pin->timer));
    return c;
  }

  // Which compare output the registers are modelled for: --register-pin,
  // else the signal's name, else the port pin the ELF says the signal is
  // (none of them: OC1A, for the chip's pin without a signal). Sets pin_ and
  // reg_of_ when the capture traces that pin's registers; else returns why not.
  std::string judged_pin(const CaptureHeader& h, const std::string& signal) {
    std::string name = !opt_.register_pin.empty() ? opt_.register_pin : signal.empty() ? "OC1A" : signal;
    const FirmwareInfo* fw = opt_.firmware;
    if (opt_.register_pin.empty() && fw && !compare_output(name))
      if (std::string out = fw->compare_output(name); !out.empty()) name = out;
    const std::optional<CompareOutput> out = compare_output(name);
    if (!out) {
      const auto traced = fw ? std::find_if(fw->pins.begin(), fw->pins.end(), [&](auto& p) { return p.name == name; })
                             : std::vector<FirmwareInfo::PortPin>::const_iterator{};
      if (fw && traced != fw->pins.end())
        return fmt::format("the signal '{}' is port {} pin {} of the {} ({}), not a compare output: no timer's "
                           "registers drive it",
                           name, traced->port, traced->pin, fw->mcu, fw->file);
      if (is_compare_output(name))
        return fmt::format("{} is not a compare output servoscope models (OC0A, OC0B, OC1A, OC1B, OC2A, OC2B, the "
                           "ATmega8's OC2)",
                           name);
      return fmt::format("the signal '{}' is not named for a compare output (OC1A, OC1B, OC0A, OC2A…), the pins the "
                         "traced timer registers drive; if it is one, give --register-pin OC1A (or the one it is)",
                         name);
    }
    TimerSignals regs = timer_signals(h, *out);
    if (!regs.missing.empty()) {
      std::string list;
      for (const auto& m : regs.missing) list += (list.empty() ? "" : ", ") + m;
      return fmt::format("{} is driven by Timer{}, and the capture does not trace {}: the pin cannot be rebuilt",
                         out->name(), out->timer, list);
    }
    pin_ = out;
    reg_of_ = std::move(regs.regs);
    return {};
  }

  // Every judged pulse is k times what the registers give at the clock used:
  // name the clock that would make them agree, and where to give it.
  std::string clock_hint(double k) const {
    const double f = opt_.clock_hz / k;
    double best = 0;
    for (double c : kClocks)
      if (std::fabs(c / f - 1) < 0.005) best = c;
    const std::string given = fmt::format("{:g} MHz", opt_.clock_hz / 1e6);
    return fmt::format("every pulse is {:.4g}× the width the Timer{} registers give at {} ({}): {} — give --clock {:g}MHz, "
                       "or --elf FIRMWARE.elf, which records F_CPU",
                       k, pin_->timer, given, r_.clock_source,
                       best > 0 ? fmt::format("the MCU clock is probably {:g} MHz", best / 1e6)
                                : fmt::format("a clock of {:.6g} MHz would make them agree", f / 1e6),
                       (best > 0 ? best : f) / 1e6);
  }

  bool has_logged() const { return !opt_.state_signal.empty() || logged_feed_ != nullptr; }

  void advance(Tick t) {
    if (logged_feed_) logged_feed_->advance(t, ts_, logged_);
    if (expected_feed_) expected_feed_->advance(t, ts_, expected_);
  }

  // A change of the state signal (or of one bit of a group of signals).
  void state_value(std::size_t part, Tick t, Value v, std::uint32_t line) {
    std::uint64_t state = state_bits_.set(part, v);
    if (state > 12) {
      // not a Para-analyzer state (other pins of the port in use?): the
      // pulses under it are counted in state 0, no decision, and said so
      if (bad_states_++ == 0) bad_state_ = {state, line};
      state = 0;
    }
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
  StateBits state_bits_;
  std::uint64_t bad_states_ = 0, zero_widths_ = 0;   // state values above 12; pulses of 0 s
  std::pair<std::uint64_t, std::uint32_t> bad_state_;  // the first: value, line
  std::uint32_t zero_line_ = 0;
  std::size_t reg_first_ = SIZE_MAX;                    // first register probe
  std::optional<CompareOutput> pin_;                       // the compare output the registers are modelled for
  std::vector<std::pair<std::uint32_t, TimerReg>> reg_of_;  // register probes: signal, register
  std::optional<RegisterCheck> registers_;
  std::optional<ChipPin> chip_;  // --chip-pin: the registers' pin is the one judged
  std::uint32_t chip_line_ = 0;   // the register write the chip's edges follow from
  bool header_seen_ = false, started_ = false;
  Tick start_ = 0, last_t_ = 0;   // the capture's first instant; the latest value's (cut_short)
};

// What a read stopped early did to a result: the doubt or warning that says
// so, in every report. `live`: a watch, which a stop ends normally.
void mark_cut(FileResult& r, FileResult::Cut cut, bool live) {
  const std::string read = fmt::format("{} of input{}, to {} of the capture",
                                       cut.bytes ? fmt::format("{} bytes", cut.bytes) : std::string("part"),
                                       cut.bytes ? " read" : "", format_instant(r.end, r.timescale, r.timescale.tick_seconds()));
  if (cut.error) {
    r.doubts.push_back({"input", fmt::format("the stream broke off: {}: error: {}; judged on the {} before it",
                                             format_location(cut.at), cut.why, read),
                        cut.at.line});
  } else if (live) {
    r.warnings.add({r.file, 0, 0}, fmt::format("watched until {}: {}", cut.why == "--duration" ? "--duration ran out" : cut.why, read));
  } else {
    r.doubts.push_back({"interrupted", fmt::format("the run was interrupted by {} after {}: the rest was not judged", cut.why, read), 0});
  }
  r.cut = std::move(cut);
}

// Reads the capture into `p`; a read stopped early (Interrupted, or on a
// live stream an input error) is judged as far as it got. Returns the format.
template <class Cut>
std::string read_judged(const std::string& name, const AnalysisOptions& options, Cut&& cut_short,
                        const std::function<std::string()>& read) {
  try {
    return read();
  } catch (const Interrupted& e) {
    if (!cut_short(FileResult::Cut{e.why(), e.bytes(), false, {}}))
      throw InputError({name, 0, 0}, fmt::format("{} before the capture's header was read: nothing to judge",
                                                 e.why() == "--duration" ? "--duration ran out" : "interrupted by " + e.why()));
  } catch (const InputError& e) {
    if (!options.live || !cut_short(FileResult::Cut{e.message(), options.source ? options.source->given() : 0, true, e.where()})) throw;
  }
  return "";
}

}  // namespace

namespace {

// The capture through `sink`: from options.source when the caller holds it
// in memory, else from the file (standard input for "-").
std::string read_into(const std::string& file, const AnalysisOptions& options, CaptureSink& sink, Warnings& warnings) {
  return options.source ? read_capture(*options.source, capture_name(file), options.format, sink, warnings, options.analog,
                                      options.live)
                        : read_capture(file, options.format, sink, warnings, options.analog, options.progress, options.pieces);
}

FileResult analyse_once(const std::string& file, const AnalysisOptions& options) {
  const std::string name = capture_name(file);
  FileResult r;
  r.file = name;
  r.violations = ViolationLog(options.max_violations);
  Pipeline p(name, options, r);
  std::optional<FileResult::Cut> cut;
  const std::string format = read_judged(name, options, [&](FileResult::Cut c) {
    if (!p.cut_short()) return false;
    cut = std::move(c);
    return true;
  }, [&] { return read_into(file, options, p, r.warnings); });
  if (cut) mark_cut(r, std::move(*cut), options.live);
  else r.format = format;
  r.violations.set_observer({});  // it names the pipeline, which is gone once r is returned
  return r;
}

// One reader feeding several pipelines (analyse_signals): each asks for its
// probes; a probe two of them share is followed once and handed to both.
class Fanout final : public CaptureSink {
 public:
  explicit Fanout(std::vector<std::unique_ptr<Pipeline>>& p) : p_(p) {}

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    std::vector<Probe> all;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const std::vector<Probe> mine = p_[i]->on_header(h);
      for (std::size_t k = 0; k < mine.size(); ++k) {
        std::size_t g = 0;
        while (g < all.size() && !(all[g].signal == mine[k].signal && all[g].bit == mine[k].bit)) ++g;
        if (g == all.size()) {
          all.push_back(mine[k]);
          routes_.emplace_back();
        }
        routes_[g].push_back({i, k});
      }
    }
    return all;
  }
  void on_value(std::size_t g, Tick t, Value v, std::uint32_t line) override {
    for (auto [i, k] : routes_[g]) p_[i]->on_value(k, t, v, line);
  }
  void on_start(Tick start) override {
    for (auto& p : p_) p->on_start(start);
  }
  void on_resolution(Femtos f) override {
    for (auto& p : p_) p->on_resolution(f);
  }
  void on_edge_metrics(std::size_t g, const EdgeMetrics& m) override {
    for (auto [i, k] : routes_[g]) p_[i]->on_edge_metrics(k, m);
  }
  void on_levels(std::size_t g, const AnalogLevels& l) override {
    for (auto [i, k] : routes_[g]) p_[i]->on_levels(k, l);
  }
  void on_doubt(std::string_view figure, const std::string& reason, std::uint32_t line) override {
    for (auto& p : p_) p->on_doubt(figure, reason, line);
  }
  TapWindow analog_tap(std::size_t g) override {
    for (auto [i, k] : routes_[g])
      if (TapWindow w = p_[i]->analog_tap(k); w.tap) return w;
    return {};
  }
  void on_end(Tick start, Tick end) override {
    for (auto& p : p_) p->on_end(start, end);
  }

 private:
  std::vector<std::unique_ptr<Pipeline>>& p_;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> routes_;  // probe → (pipeline, its probe)
};

// No --signal and several channels: the one that looks like a servo
// signal, when exactly one does, found by reading the file once more
// (scan.hpp); else the error lists what each channel holds.
FileResult analyse_chosen(const std::string& file, const AnalysisOptions& options) {
  try {
    return analyse_once(file, options);
  } catch (const AmbiguousSignal& e) {
    if (!options.signal.empty() || options.source || file == "-") throw;
    const ScanResult scan = scan_capture(file, options);
    std::vector<const ChannelScan*> servos;
    std::string listing;
    for (const ChannelScan& c : scan.channels) {
      if (c.servo) servos.push_back(&c);
      if (listing.size() < 4000) listing += fmt::format("\n  {}: {}{}", c.name, c.why, c.servo ? " — a servo signal" : "");
    }
    if (servos.size() != 1)
      throw InputError(e.where(), fmt::format("{} channels, {} of them like a servo signal{}; choose one with --signal:{}",
                                              scan.channels.size(), servos.size(),
                                              options.spec ? " by the spec" : " (0.5–2.5 ms every 10–30 ms)", listing));
    AnalysisOptions o = options;
    o.signal = servos[0]->name;
    FileResult r = analyse_once(file, o);
    r.warnings.add({r.file, 0, 0},
                   fmt::format("{} chosen of {} channels: the only one that looks like a servo signal ({}); --signal "
                               "chooses another",
                               servos[0]->name, scan.channels.size(), servos[0]->why));
    return r;
  }
}

}  // namespace

// A [dynamixel] spec describes packets on a bus, which pulses cannot be held to.
static void refuse_serial_spec(const AnalysisOptions& options) {
  if (options.spec && options.spec->dynamixel)
    throw InputError({options.spec->path, 0, 0},
                     "this spec describes a Dynamixel servo on a serial bus ([dynamixel]), not pulses: check it with "
                     "`servoscope check` or list its packets with `servoscope decode`");
}

FileResult analyse(const std::string& file, const AnalysisOptions& options) {
  refuse_serial_spec(options);
  FileResult sim = analyse_chosen(file, options);
  const std::uint64_t mismatches = sim.violations.count(Rule::register_mismatch);
  // The simulator's pin does not follow the registers: what the firmware
  // would do on the chip is the pin rebuilt from them, so the rules are
  // judged there, once, and the simulator's pin is reported untrusted — one
  // finding, not a pile of violations of three rules. (A capture held in
  // memory or on standard input cannot be read twice: it keeps the
  // simulator's verdict.)
  // (A clock off by a constant factor is the user's to correct: the warning names it.)
  if (options.chip_pin || mismatches == 0 || options.source || options.live || file == "-" || sim.clock_ratio > 0 || sim.cut)
    return sim;  // (a watch says each violation once, as it comes)
  AnalysisOptions o = options;
  o.chip_pin = true;
  o.signal = sim.signal;  // as chosen, however
  o.register_pin = sim.register_pin;  // the pin the rule judged, however it was known
  FileResult chip = analyse_once(file, o);
  chip.signal = sim.signal;
  chip.register_artefacts = sim.register_artefacts;
  chip.clock_hz = sim.clock_hz;
  chip.clock_source = sim.clock_source;
  chip.simulator = FileResult::SimulatorPin{sim.signal, sim.pulses(), mismatches, sim.register_cause};
  chip.doubts.push_back(
      {"simulator",
       fmt::format("the simulator's pin {} ({} pulses) does not follow the {} registers ({} register-mismatch): "
                   "{}. The rules are judged on the pin the chip draws from those registers",
                   sim.signal, sim.pulses(), sim.register_pin.size() > 2 ? "Timer" + sim.register_pin.substr(2, 1) : "timer", mismatches, sim.register_cause),
       0});
  return chip;
}

std::vector<FileResult> analyse_signals(const std::string& file, const AnalysisOptions& options,
                                        const std::vector<SignalRequest>& requests) {
  refuse_serial_spec(options);
  for (const auto& q : requests)
    if (q.spec) {
      AnalysisOptions o;
      o.spec = q.spec;
      refuse_serial_spec(o);
    }
  if (requests.size() == 1) {
    AnalysisOptions o = options;
    o.signal = requests[0].signal;
    if (requests[0].spec) o.spec = requests[0].spec;
    if (requests[0].listener) o.listener = requests[0].listener;
    return {analyse(file, o)};
  }
  const std::string name = capture_name(file);
  std::vector<AnalysisOptions> opts(requests.size(), options);
  std::vector<FileResult> results(requests.size());
  std::vector<std::unique_ptr<Pipeline>> pipelines;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    opts[i].signal = requests[i].signal;
    if (requests[i].spec) opts[i].spec = requests[i].spec;
    opts[i].listener = requests[i].listener;
    results[i].file = name;
    results[i].violations = ViolationLog(options.max_violations);
    pipelines.push_back(std::make_unique<Pipeline>(name, opts[i], results[i]));
  }
  Fanout fan(pipelines);
  Warnings warnings;
  std::optional<FileResult::Cut> cut;
  const std::string format = read_judged(name, options, [&](FileResult::Cut c) {
    for (auto& p : pipelines)
      if (!p->cut_short()) return false;
    cut = std::move(c);
    return true;
  }, [&] { return read_into(file, options, fan, warnings); });
  pipelines.clear();  // (their violation observers go with them)
  for (FileResult& r : results) {
    if (cut) mark_cut(r, *cut, options.live);
    else r.format = format;
    for (const Warning& w : warnings.list()) r.warnings.add(w.at, w.message);  // the reader's, for every signal
  }
  return results;
}

}  // namespace servoscope
