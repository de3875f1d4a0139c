#include "pwm_stage.hpp"

#include <fmt/format.h>

#include <algorithm>


namespace servoscope {
namespace {

// The registers of `slice` the capture traces (32-bit, each signal once),
// and PWM_EN; what it lacks of those the pin cannot be rebuilt without.
struct SliceSignals {
  std::vector<std::pair<std::uint32_t, PwmReg>> regs;
  std::vector<std::string> missing;
};
SliceSignals slice_signals(const CaptureHeader& h, int slice) {
  SliceSignals s;
  for (const auto& v : h.vars) {
    const std::optional<PwmRegister> reg = pwm_register(v.name);
    if (!reg || v.is_real || (reg->slice != slice && reg->reg != PwmReg::en && reg->reg != PwmReg::intr)) continue;
    if (std::any_of(s.regs.begin(), s.regs.end(), [&](auto& x) { return x.first == v.signal || x.second == reg->reg; })) continue;
    s.regs.emplace_back(v.signal, reg->reg);
  }
  // CTR, PWM_EN and PWM_INTR are optional: a counter never written starts
  // at 0, CSR.EN starts the slice as well as PWM_EN does, and the interrupt
  // (which the firmware clears by writing it) says only how it was paced
  for (PwmReg r : {PwmReg::csr, PwmReg::div, PwmReg::cc, PwmReg::top})
    if (std::none_of(s.regs.begin(), s.regs.end(), [&](auto& x) { return x.second == r; }))
      s.missing.push_back(pwm_register_name(slice, r));
  if (!s.missing.empty()) s.regs.clear();
  return s;
}

}  // namespace

// No --signal and several 1-bit signals: when exactly one of them is a GPIO
// whose slice's registers the capture traces, that is the servo's pin.
std::optional<SignalChoice> PwmStage::default_output(const CaptureHeader& h) {
  if (!opt_.signal.empty()) return std::nullopt;
  std::optional<std::string> path;
  std::optional<PwmChannel> ch;
  std::size_t one_bit = 0;
  for (const auto& v : h.vars) {
    if (v.width != 1 || v.is_real) continue;
    ++one_bit;
    if (gpio_number(v.name) < 0) continue;
    const std::optional<PwmChannel> c = pwm_channel(v.name);
    if (!slice_signals(h, c->slice).missing.empty()) continue;
    if (path && *path != v.path) return std::nullopt;  // two of them: not for servoscope to pick
    path = v.path;
    ch = c;
  }
  if (!path) return std::nullopt;
  SignalChoice c = select_signal(h, file_, *path);
  r_.warnings.add({file_, 0, 0}, fmt::format("{} of the {} 1-bit signals chosen: the GPIO the traced PWM slice {} "
                                             "registers drive ({}; --signal chooses another)",
                                             c.display, one_bit, ch->slice, ch->name()));
  return c;
}

// Which channel the registers are modelled for: --register-pin, else the
// signal's name (GPIOn). Sets ch_ and reg_of_ when the capture traces that
// slice's registers; else returns why not.
std::string PwmStage::judged_channel(const CaptureHeader& h, const std::string& signal) {
  const std::string name = !opt_.register_pin.empty() ? opt_.register_pin : signal;
  const std::optional<PwmChannel> ch = pwm_channel(name);
  if (!ch)
    return fmt::format("the signal '{}' is not named for a GPIO (GPIO0 … GPIO29) or a PWM channel (PWM0A … "
                       "PWM7B), the pins the traced PWM registers drive; if it is one, give --register-pin PWM0A "
                       "(or the one it is)",
                       name.empty() ? std::string("(none)") : name);
  SliceSignals regs = slice_signals(h, ch->slice);
  if (!regs.missing.empty()) {
    std::string list;
    for (const auto& m : regs.missing) list += (list.empty() ? "" : ", ") + m;
    return fmt::format("{} is PWM slice {} channel {} ({}), and the capture does not trace {}: the pin cannot be "
                       "rebuilt",
                       name, ch->slice, ch->ch ? 'B' : 'A', ch->name(), list);
  }
  ch_ = ch;
  reg_of_ = std::move(regs.regs);
  return {};
}

void PwmStage::choose(const CaptureHeader& h, const std::string& name, std::vector<Probe>& probes, Edge edge) {
  ts_ = h.timescale;
  first_ = probes.size();
  // a name in the block's namespace that is none of its registers: said, not skipped in silence
  std::string unknown;
  for (const auto& v : h.vars)
    if (pwm_namespace(v.name) && !pwm_register(v.name)) unknown += (unknown.empty() ? "" : ", ") + v.name;
  if (!unknown.empty())
    r_.warnings.add({file_, 0, 0}, fmt::format("{}: not a register of the RP2040's PWM block (PWM_CH0_CSR/DIV/CTR/CC/"
                                               "TOP … PWM_CH7_*, PWM_EN, PWM_INTR/INTE/INTF/INTS): ignored",
                                               unknown));
  if ((opt_.registers && opt_.spec) || opt_.chip_pin) {
    const std::string why = judged_channel(h, name);
    if (opt_.chip_pin && !ch_) throw InputError({file_, 0, 0}, "the chip's pin cannot be rebuilt: " + why);
    if (!ch_ && !why.empty()) r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] = why;
  }
  if (opt_.chip_pin) {
    chip_.emplace(h.timescale, clock_hz(), *ch_, [this, edge](Tick t, int level) { edge(t, level, chip_line_); });
    chip_drawn_ = true;
    r_.not_judged[static_cast<std::size_t>(Rule::register_mismatch)] =
        "the pulses judged are the registers' own (the chip's pin, rebuilt from them)";
  }
  for (auto& [signal, reg] : reg_of_) probes.push_back({signal, -1});
}

void PwmStage::begin(ViolationLog& log) {
  r_.checked[static_cast<std::size_t>(Rule::register_mismatch)] = !reg_of_.empty() && !chip_;
  if (reg_of_.empty() || chip_) return;
  check_.emplace(ts_, clock_hz(), *ch_, log);
  r_.clock_hz = clock_hz();
  r_.clock_source = opt_.clock_source.empty() ? "the RP2040's default clk_sys" : opt_.clock_source;
}

// DIV.INT = 0 is no error of the trace: the datasheet's divider slows the
// count "by up to a factor of 256", and only INT = 0 reaches 256. pico-sdk
// refuses it (an integer part ≥ 1), so it is said, where it was written.
void PwmStage::note_div(std::uint32_t v, std::uint32_t line) {
  if (((v >> 4) & 0xffu) != 0 || div_zero_said_) return;
  div_zero_said_ = true;
  r_.warnings.add({file_, line, 0},
                  fmt::format("{} = {:#x}: DIV.INT is 0, which divides clk_sys by 256 + {}/16 (the largest divisor "
                              "the datasheet's 8.4 divider has; pico-sdk refuses an integer part below 1)",
                              pwm_register_name(ch_->slice, PwmReg::div), v, v & 0xfu));
}

void PwmStage::write(std::size_t probe, Tick t, Value v, std::uint32_t line) {
  const PwmReg reg = reg_of_[probe - first_].second;
  if (!v.known) return;
  const auto value = static_cast<std::uint32_t>(v.bits);
  if (reg == PwmReg::div) note_div(value, line);
  if (check_) check_->write(t, reg, value);
  if (chip_) {
    chip_line_ = line;
    chip_->write(t, reg, value);
  }
}

void PwmStage::draw_to(Tick end) {
  if (!chip_) return;
  chip_->run_until(end);
  if (chip_->exhausted())
    r_.doubts.push_back({"chip", fmt::format("the chip's pin is rebuilt only part of the way: PWM slice {} toggles "
                                             "{} more than {} times, no servo signal",
                                             ch_->slice, ch_->name(), ChangeBudget::kFree),
                         0});
  if (chip_->pin().gated())
    r_.doubts.push_back({"chip", fmt::format("the chip's pin is rebuilt only part of the way: PWM slice {} counts on "
                                             "its B pin's input (CSR.DIVMODE {}), which the registers do not hold",
                                             ch_->slice, chip_->pin().regs().divmode()),
                         0});
}

void PwmStage::end(Tick end) {
  if (!check_) return;
  check_->finish(end);
  const std::size_t rule = static_cast<std::size_t>(Rule::register_mismatch);
  if (r_.violations.count(Rule::register_mismatch)) r_.register_cause = check_->diagnosis();
  const std::string slice = fmt::format("PWM slice {}", ch_->slice);
  if (check_->gated() && check_->judged() == 0) {
    r_.checked[rule] = false;
    r_.not_judged[rule] = fmt::format("{} counts on its B pin's input (CSR.DIVMODE gated or edge-counting), a count "
                                      "the registers do not hold: {} cannot be rebuilt",
                                      slice, ch_->name());
  } else if (!check_->ever_ran()) {
    r_.checked[rule] = false;
    r_.not_judged[rule] = fmt::format("{} never runs in the capture (neither CSR.EN nor PWM_EN set){}: the pin is "
                                      "not the PWM's, and its registers say nothing of it",
                                      slice, check_->not_running() ? fmt::format(", yet the pin pulses {} times",
                                                                                 check_->not_running())
                                                                   : "");
  } else if (check_->exhausted()) {
    const std::string why = fmt::format("past {} the {} registers toggle {} more than {} times: no servo signal, and "
                                        "more than servoscope models",
                                        format_instant(check_->exhausted_at(), ts_, ts_.tick_seconds()), slice,
                                        ch_->name(), ChangeBudget::kFree);
    if (check_->judged() == 0) {
      r_.checked[rule] = false;
      r_.not_judged[rule] = why;
    } else {
      r_.warnings.add({file_, 0, 0}, "register-mismatch judged only in part: " + why);
    }
  } else if (check_->gated()) {
    r_.warnings.add({file_, 0, 0}, fmt::format("register-mismatch judged only until {} counted on its B pin's input "
                                               "(CSR.DIVMODE), which the registers do not hold",
                                               slice));
  } else if (const double k = check_->width_ratio(); k > 0) {
    r_.clock_ratio = k;
    r_.warnings.add({file_, 0, 0},
                    fmt::format("every pulse is {:.4g}× the width the {} registers give at {:g} MHz ({}): a clk_sys "
                                "of {:.6g} MHz would make them agree — give --clock",
                                k, slice, clock_hz() / 1e6, r_.clock_source, clock_hz() / k / 1e6));
  }
}

}  // namespace servoscope
