// Internal to the pipeline: the timer registers a capture traces (simavr's
// OCR1AL/H, TCCR1A/B, ICR1L/H, OCR2A…) and what they say of the pin judged.
// It chooses the compare output they are modelled for (--register-pin, the
// signal's name, the ELF's port pins), follows their writes, and either
// judges the capture's pin against them (register-mismatch, RegisterCheck)
// or, with --chip-pin, draws the pin the chip would (ChipPin) for the rules
// to judge instead. At the capture's end it says what it could not judge,
// and why, in the result.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "servoscope/check/analysis.hpp"
#include "servoscope/check/chip_pin.hpp"
#include "servoscope/check/register_check.hpp"
#include "servoscope/read/signal_select.hpp"
#include "register_signals.hpp"

namespace servoscope {

class TimerStage {
 public:
  using Edge = std::function<void(Tick t, int level, std::uint32_t line)>;
  TimerStage(const std::string& file, const AnalysisOptions& o, FileResult& r) : file_(file), opt_(o), r_(r) {}

  // No --signal and several 1-bit signals: the compare output the traced
  // registers drive, when exactly one is named for one (said in a warning).
  std::optional<SignalChoice> default_output(const CaptureHeader& h);

  // Once the signal is chosen (`name`: its name; "" when the chip's pin is
  // judged without one): the pin the registers are modelled for, and, when
  // the capture traces them, their probes, appended to `probes`. `chip`: the
  // rules judge the chip's pin, drawn through `edge`.
  void choose(const CaptureHeader& h, const std::string& name, std::vector<Probe>& probes, Edge edge);
  bool modelled() const { return pin_.has_value(); }
  std::string pin_name() const { return pin_->name(); }
  bool chip() const { return chip_.has_value(); }
  // With a spec: the register rule, when the registers are traced and the
  // chip's pin is not the one judged.
  void begin(ViolationLog& log);
  bool judging() const { return registers_.has_value(); }

  bool owns(std::size_t probe) const { return probe >= first_; }
  // A write of register probe `probe` (its value: an 8-bit register).
  void write(std::size_t probe, Tick t, Value v, std::uint32_t line);
  void run_until(Tick t) {
    if (chip_) chip_->run_until(t);
  }
  void on_pulse(const Pulse& p, int state) {
    if (registers_) registers_->on_pulse(p, state);
  }
  // The capture ends at `end`: the chip's pin drawn to it (its last edges
  // come before the pulse detector's end), then, after the rules' ends, what
  // the register rule found and could not judge, in the result.
  void draw_to(Tick end);
  void end(Tick end);

 private:
  std::string judged_pin(const CaptureHeader& h, const std::string& signal);
  std::string clock_hint(double k) const;

  const std::string& file_;
  const AnalysisOptions& opt_;
  FileResult& r_;
  Timescale ts_;
  std::size_t first_ = SIZE_MAX;                            // the first register probe
  std::optional<CompareOutput> pin_;                        // the compare output the registers are modelled for
  std::vector<std::pair<std::uint32_t, TimerReg>> reg_of_;  // register probes: signal, register
  std::optional<RegisterCheck> registers_;
  std::optional<ChipPin> chip_;  // --chip-pin: the registers' pin is the one judged
  std::uint32_t chip_line_ = 0;  // the register write the chip's edges follow from
};

}  // namespace servoscope
