#include "timer_stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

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

}  // namespace

// No --signal and several 1-bit signals: when exactly one of them is named
// for a compare output whose timer registers the capture traces (OC1A
// beside OCR1AL/H and TCCR1A/B), that is the servo pin — chosen, and said so.
std::optional<SignalChoice> TimerStage::default_output(const CaptureHeader& h) {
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
std::string TimerStage::judged_pin(const CaptureHeader& h, const std::string& signal) {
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

void TimerStage::choose(const CaptureHeader& h, const std::string& name, std::vector<Probe>& probes, Edge edge) {
  ts_ = h.timescale;
  first_ = probes.size();
  if ((opt_.registers && opt_.spec) || opt_.chip_pin) {
    const std::string why = judged_pin(h, name);
    if (opt_.chip_pin && !pin_) throw InputError({file_, 0, 0}, "the chip's pin cannot be rebuilt: " + why);
    if (!pin_ && !why.empty() && traces_timer_registers(h))
      r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = why;
  }
  if (opt_.chip_pin) {
    chip_.emplace(h.timescale, opt_.clock_hz, *pin_, [this, edge](Tick t, int level) { edge(t, level, chip_line_); });
    chip_drawn_ = true;
    r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] =
        "the pulses judged are the registers' own (the chip's pin, rebuilt from them)";
  }
  for (auto& [signal, reg] : reg_of_) probes.push_back({signal, -1});
}

void TimerStage::begin(ViolationLog& log) {
  r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = !reg_of_.empty() && !chip_;
  if (reg_of_.empty() || chip_) return;
  auto traced = [&](TimerReg r) { return std::any_of(reg_of_.begin(), reg_of_.end(), [&](auto& x) { return x.second == r; }); };
  registers_.emplace(ts_, opt_.clock_hz, *pin_, log, traced(TimerReg::icr_l) && traced(TimerReg::icr_h),
                     traced(TimerReg::ocr_a_l));
  r_.clock_hz = opt_.clock_hz;
  r_.clock_source = opt_.clock_source.empty() ? "the default" : opt_.clock_source;
}

void TimerStage::write(std::size_t probe, Tick t, Value v, std::uint32_t line) {
  const TimerReg reg = reg_of_[probe - first_].second;
  if (v.known && registers_) registers_->write(t, reg, static_cast<std::uint8_t>(v.bits));
  if (v.known && chip_) {
    chip_line_ = line;
    chip_->write(t, reg, static_cast<std::uint8_t>(v.bits));
  }
}

void TimerStage::draw_to(Tick end) {
  if (chip_) {
    chip_->run_until(end);
    if (chip_->exhausted())
      r_.doubts.push_back({"chip", fmt::format("the chip's pin is rebuilt only part of the way: the Timer{} registers "
                                               "toggle it more than {} times, no servo signal",
                                               pin_->timer, ChangeBudget::kFree),
                           0});
  }
}

void TimerStage::end(Tick end) {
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
          ChangeBudget::kFree);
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
}

// Every judged pulse is k times what the registers give at the clock used:
// name the clock that would make them agree, and where to give it.
std::string TimerStage::clock_hint(double k) const {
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

}  // namespace servoscope
