#include "servoscope/check/analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cctype>
#include <memory>
#include <optional>

#include "servoscope/read/formats.hpp"
#include "servoscope/check/register_check.hpp"
#include "servoscope/read/signal_select.hpp"
#include "chip_pin.hpp"
#include "register_signals.hpp"
#include "state_bits.hpp"
#include "state_feeds.hpp"

namespace servoscope {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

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
  }

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    ts_ = h.timescale;
    r_.timescale = h.timescale;
    r_.resolution = std::max(r_.resolution, h.timescale.fs_per_tick);
    SignalChoice c;
    try {
      c = select_signal(h, file_, opt_.signal);
    } catch (const InputError&) {
      if (std::optional<SignalChoice> oc1a = default_oc1a(h)) {
        c = *oc1a;
      } else if (opt_.chip_pin) {
        // the chip's pin needs no signal of the capture, only its registers
        c.display = "OC1A";
        c.probe = {0, -1};
      } else {
        throw;
      }
    }
    r_.signal = c.display;
    std::vector<Probe> probes{c.probe};
    if (!opt_.state_signal.empty()) {
      const auto parts = StateBits::parts(opt_.state_signal);
      for (auto part : parts)
        probes.push_back(parts.size() == 1 ? select_value(h, file_, part).probe : select_signal(h, file_, part).probe);
      state_bits_ = StateBits(parts.size());
    }
    reg_first_ = probes.size();
    if ((opt_.registers && opt_.spec) || opt_.chip_pin) reg_of_ = timer1_register_signals(h);
    if (opt_.chip_pin) {
      if (reg_of_.empty())
        throw InputError({file_, 0, 0}, "the chip's pin is rebuilt from the Timer1 registers, and this capture does not "
                                        "trace them (OCR1AL and TCCR1B at least)");
      chip_.emplace(h.timescale, opt_.clock_hz, [this](Tick t, int level) {
        advance(t);
        detector_.level(t, Value{static_cast<std::uint64_t>(level), true}, chip_line_);
      });
      r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] =
          "the pulses judged are the registers' own (the chip's pin, rebuilt from them)";
    } else if (!reg_of_.empty()) {
      // the registers describe OC1A only: any other pin is not judged by them, and said so
      std::string pin = opt_.register_pin.empty() ? signal_name(h, c.probe.signal) : opt_.register_pin;
      // the ELF's trace declarations say which port pin the signal is
      if (opt_.register_pin.empty() && opt_.firmware)
        if (std::string out = opt_.firmware->compare_output(pin); !out.empty()) pin = out;
      if (!iequals(pin, "OC1A")) {
        const FirmwareInfo* fw = opt_.firmware;
        const auto traced = fw ? std::find_if(fw->pins.begin(), fw->pins.end(), [&](auto& p) { return p.name == pin; })
                               : std::vector<FirmwareInfo::PortPin>::const_iterator{};
        r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] =
            fw && traced != fw->pins.end()
                ? fmt::format("the signal '{}' is port {} pin {} of the {} ({}), not OC1A: the Timer1 registers do not "
                              "drive it",
                              pin, traced->port, traced->pin, fw->mcu, fw->file)
            : is_compare_output(pin)
                ? fmt::format("{} is not OC1A: servoscope's register model draws Timer1's OC1A only", pin)
                : fmt::format("the signal '{}' is not named OC1A, the pin the Timer1 registers drive; if it is "
                              "OC1A, give --register-pin OC1A",
                              pin);
        reg_of_.clear();
      }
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
        registers_.emplace(h.timescale, opt_.clock_hz, r_.violations);
        r_.clock_hz = opt_.clock_hz;
        r_.clock_source = opt_.clock_source.empty() ? "the default" : opt_.clock_source;
      }
    }
    if (opt_.listener) opt_.listener->on_start(r_.signal, h.timescale);
    return probes;
  }

  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    if (probe >= reg_first_) {
      const T1Reg reg = reg_of_[probe - reg_first_].second;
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
                                                   format_instant(ts_.seconds(end), ts_.tick_seconds()),
                                                   format_instant(seconds_from_femtos(opt_.until), ts_.tick_seconds())));
    }
    r_.start = start;
    r_.end = end;
    if (chip_) {
      chip_->run_until(end);
      if (chip_->exhausted())
        r_.doubts.push_back({"chip", fmt::format("the chip's pin is rebuilt only part of the way: the Timer1 registers "
                                                 "toggle it more than {} times, no servo signal",
                                                 Timer1Pin::kMaxChanges),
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
      if (registers_->judged() == 0 && registers_->disconnected() > 0) {
        r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = false;
        r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = fmt::format(
            "COM1A is 00 ({}): OC1A is disconnected, so the pin is a port bit that software drives and the Timer1 "
            "registers say nothing of it",
            registers_->tccr1a_written() ? "as TCCR1A was written" : "TCCR1A never written, its reset value");
      } else if (registers_->exhausted()) {
        const std::string why = fmt::format(
            "past {} the Timer1 registers toggle OC1A more than {} times: no servo signal, and more than servoscope "
            "models", format_instant(ts_.seconds(registers_->exhausted_at()), ts_.tick_seconds()), Timer1Pin::kMaxChanges);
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
        r_.warnings.add({file_, 0, 0}, fmt::format("{} pulses while COM1A was 00 (OC1A disconnected) were not compared "
                                                   "with the Timer1 registers", registers_->disconnected()));
      }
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

  // No --signal and several 1-bit signals: when the capture traces the Timer1
  // registers and one of the signals is named OC1A, that is the servo pin
  // the registers drive — chosen, and said so.
  std::optional<SignalChoice> default_oc1a(const CaptureHeader& h) {
    if (!opt_.signal.empty() || timer1_register_signals(h).empty()) return std::nullopt;
    std::optional<std::string> name;
    std::size_t one_bit = 0;
    for (const auto& v : h.vars) {
      if (v.width != 1 || v.is_real) continue;
      ++one_bit;
      if (iequals(v.name, "OC1A")) {
        if (name && *name != v.path) return std::nullopt;  // two of them: not for servoscope to pick
        name = v.path;
      }
    }
    if (!name) return std::nullopt;
    SignalChoice c = select_signal(h, file_, *name);
    r_.warnings.add({file_, 0, 0}, fmt::format("{} of the {} 1-bit signals chosen: the pin the traced Timer1 registers "
                                               "drive (--signal chooses another)",
                                               c.display, one_bit));
    return c;
  }

  // Every judged pulse is k times what the registers give at the clock used:
  // name the clock that would make them agree, and where to give it.
  std::string clock_hint(double k) const {
    const double f = opt_.clock_hz / k;
    double best = 0;
    for (double c : kClocks)
      if (std::fabs(c / f - 1) < 0.005) best = c;
    const std::string given = fmt::format("{:g} MHz", opt_.clock_hz / 1e6);
    return fmt::format("every pulse is {:.4g}× the width the Timer1 registers give at {} ({}): {} — give --clock {:g}MHz, "
                       "or --elf FIRMWARE.elf, which records F_CPU",
                       k, given, r_.clock_source,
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
  std::vector<std::pair<std::uint32_t, T1Reg>> reg_of_;  // register probes: signal, register
  std::optional<RegisterCheck> registers_;
  std::optional<ChipPin> chip_;  // --chip-pin: the registers' pin is the one judged
  std::uint32_t chip_line_ = 0;   // the register write the chip's edges follow from
};

}  // namespace

namespace {

FileResult analyse_once(const std::string& file, const AnalysisOptions& options) {
  FileResult r;
  r.file = file;
  r.violations = ViolationLog(options.max_violations);
  Pipeline p(file, options, r);
  r.format = options.source ? read_capture(*options.source, file, options.format, p, r.warnings, options.analog)
                            : read_capture(file, options.format, p, r.warnings, options.analog);
  return r;
}

}  // namespace

FileResult analyse(const std::string& file, const AnalysisOptions& options) {
  FileResult sim = analyse_once(file, options);
  const std::uint64_t mismatches = sim.violations.count(Rule::register_mismatch);
  // The simulator's pin does not follow the registers: what the firmware
  // would do on the chip is the pin rebuilt from them, so the rules are
  // judged there, once, and the simulator's pin is reported untrusted — one
  // finding, not a pile of violations of three rules. (A capture held in
  // memory cannot be read twice: it keeps the simulator's verdict.)
  // (A clock off by a constant factor is the user's to correct: the warning names it.)
  if (options.chip_pin || mismatches == 0 || options.source || sim.clock_ratio > 0) return sim;
  AnalysisOptions o = options;
  o.chip_pin = true;
  FileResult chip = analyse_once(file, o);
  chip.signal = sim.signal;
  chip.register_artefacts = sim.register_artefacts;
  chip.clock_hz = sim.clock_hz;
  chip.clock_source = sim.clock_source;
  chip.simulator = FileResult::SimulatorPin{sim.signal, sim.pulses(), mismatches, sim.register_cause};
  chip.doubts.push_back(
      {"simulator",
       fmt::format("the simulator's pin {} ({} pulses) does not follow the Timer1 registers ({} register-mismatch): "
                   "{}. The rules are judged on the pin the chip draws from those registers",
                   sim.signal, sim.pulses(), mismatches, sim.register_cause),
       0});
  return chip;
}

}  // namespace servoscope
