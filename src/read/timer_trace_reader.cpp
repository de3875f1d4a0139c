#include "servoscope/read/timer_trace_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <optional>
#include <cstring>
#include <vector>

#include "csv/csv_layout.hpp"
#include "servoscope/avr/timer_pin.hpp"
#include "servoscope/rp2040/pwm.hpp"

namespace servoscope {
namespace {
constexpr std::size_t kMaxTraceLine = 4096;  // `cycle,register,value` rows are short
}  // namespace
namespace {

using csv::trim;

bool integer(std::string_view s, std::uint64_t& v) {
  int base = 10;
  if (s.starts_with("0x") || s.starts_with("0X")) {
    s.remove_prefix(2);
    base = 16;
  }
  auto r = std::from_chars(s.data(), s.data() + s.size(), v, base);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

class TimerTraceReader final : public Reader {
 public:
  // (no warnings of its own: every oddity of a trace is an error or a doubt)
  TimerTraceReader(std::string file, CaptureSink& sink, Warnings&) : file_(std::move(file)), sink_(sink) {}

  void feed(std::string_view chunk) override {
    while (!chunk.empty() && !done_) {
      auto nl = chunk.find('\n');
      if (nl == std::string_view::npos) {
        tail_.append(chunk);
        if (tail_.size() > kMaxTraceLine)
          throw InputError({file_, line_ + 1, 0}, "a line longer than 4 KiB: not a timer trace");
        return;
      }
      if (tail_.empty()) {
        line(chunk.substr(0, nl));
      } else {
        tail_.append(chunk.substr(0, nl));
        line(tail_);
        tail_.clear();
      }
      chunk.remove_prefix(nl + 1);
    }
  }

  void finish() override {
    if (done_) return;
    if (!tail_.empty()) line(tail_);
    if (!body_) throw InputError({file_, line_, 0}, "timer trace without its `cycle,register,value` header row");
    run_until(last_);
    check_budget();
    sink_.on_end(0, static_cast<Tick>(last_));
  }

  bool done() const override { return done_; }

 private:
  [[noreturn]] void fail(std::size_t col, const std::string& msg) const {
    throw InputError({file_, line_, static_cast<std::uint32_t>(col)}, msg);
  }

  void edge(std::uint64_t cycle, int level) {
    if (pin_probe_ >= 0)
      sink_.on_value(static_cast<std::size_t>(pin_probe_), static_cast<Tick>(cycle),
                     Value{static_cast<std::uint64_t>(level), true}, write_line_);
  }

  // The pin model stops past its budget of changes: a trace that needs more
  // is refused where the model got to, not rebuilt for hours.
  void check_budget() const {
    if (pwm_ && pwm_->exhausted()) throw InputError({file_, line_, 0}, pwm_->budget().refusal(pin_name_, clock_));
    if (avr_ && avr_->exhausted()) throw InputError({file_, line_, 0}, avr_->budget().refusal("the pin", clock_));
  }

  void line(std::string_view raw) {
    ++line_;
    process(raw);
    check_budget();
  }

  void process(std::string_view raw) {
    std::string_view t = trim(raw);
    if (t.empty()) return;
    if (!body_) return header(t);
    if (t[0] == '#') return;
    const auto c1 = t.find(','), c2 = c1 == std::string_view::npos ? c1 : t.find(',', c1 + 1);
    if (c2 == std::string_view::npos) fail(1, "expected cycle,register,value");
    const std::string_view cyc = trim(t.substr(0, c1)), reg = trim(t.substr(c1 + 1, c2 - c1 - 1)),
                           val = trim(t.substr(c2 + 1));
    std::uint64_t cycle = 0, value = 0;
    if (!integer(cyc, cycle)) fail(1, fmt::format("cycle '{}' is not a whole number", cyc));
    if (cycle < last_) fail(1, fmt::format("cycle {} goes back from {}", cycle, last_));
    // every instant within 2^62 ticks (cycles), as in a VCD (base/time.hpp)
    if (cycle > static_cast<std::uint64_t>(kMaxTick))
      fail(1, fmt::format("cycle {} is beyond 2^62 cycles ({} at {} Hz), the longest capture servoscope holds", cycle,
                          format_clock(static_cast<__int128>(kMaxTick) * static_cast<Femtos>(1'000'000'000'000'000ull / clock_), 0),
                          clock_));
    if (!integer(val, value)) fail(c2 + 2, fmt::format("value '{}' is not a number", val));
    last_ = cycle;
    write_line_ = line_;
    if (pwm_) {
      if (const std::optional<PwmRegister> r = pwm_register(reg)) {
        if (value > 0xffffffffu) fail(c2 + 2, fmt::format("{} is a 32-bit register: {} is too large", reg, value));
        // another slice's registers draw another pin
        if (r->slice < 0 || r->slice == pwm_->channel().slice) return pwm_->write(cycle, r->reg, static_cast<std::uint32_t>(value));
        return pwm_->run_until(cycle);
      }
    } else {
      if (reg == "OCR1A" || reg == "OCR1B" || reg == "ICR1") {
        if (value > 0xffff) fail(c2 + 2, fmt::format("{} is a 16-bit register: {} is too large", reg, value));
        const TimerReg low = reg == "ICR1" ? TimerReg::icr_l : reg == "OCR1B" ? TimerReg::ocr_b_l : TimerReg::ocr_a_l;
        return avr_->write16(cycle, low, static_cast<std::uint16_t>(value));
      }
      if (auto r = timer_register(reg); r && r->timer == 1) {
        if (value > 0xff) fail(c2 + 2, fmt::format("{} is an 8-bit register: {} is too large", reg, value));
        return avr_->write(cycle, r->reg, static_cast<std::uint8_t>(value));
      }
    }
    if (value > 0xff) fail(c2 + 2, fmt::format("{} is an 8-bit register: {} is too large", reg, value));
    for (std::size_t i = 0; i < signals_.size(); ++i)
      if (signals_[i] == reg) {
        run_until(cycle);  // edges before this write come first
        if (signal_probe_[i] >= 0)
          sink_.on_value(static_cast<std::size_t>(signal_probe_[i]), static_cast<Tick>(cycle), Value{value, true}, line_);
        return;
      }
    fail(c1 + 2, fmt::format("unknown register '{}' ({}, or one named in `# signals`)", reg,
                             rp2040_ ? "the PWM block's: PWM_CH0_CSR … PWM_CH7_TOP, PWM_EN, PWM_INTR…" : "Timer1's"));
  }

  void header(std::string_view t) {
    if (t[0] == '#') {
      t = trim(t.substr(1));
      if (t.starts_with("clock_hz")) {
        std::uint64_t hz = 0;
        if (!integer(trim(t.substr(8)), hz) || hz == 0 || 1'000'000'000'000'000ull % hz != 0)
          fail(1, "clock_hz must be a whole number of Hz dividing 10^15 (16000000, 8000000, 20000000…)");
        clock_ = hz;
      } else if (t.starts_with("signals")) {
        std::string_view rest = trim(t.substr(7));
        while (!rest.empty()) {
          auto sp = rest.find_first_of(" ,");
          signals_.emplace_back(rest.substr(0, sp));
          rest = sp == std::string_view::npos ? std::string_view() : trim(rest.substr(sp + 1));
        }
      } else if (t.starts_with("timer")) {
        // `# timer atmega328p timer1`, or `# timer rp2040 pwm`
        if (t.find("rp2040") != std::string_view::npos && t.find("pwm") != std::string_view::npos) rp2040_ = true;
        else if (t.find("timer1") == std::string_view::npos)
          fail(1, "the timers modelled are the ATmega's Timer1 (`# timer atmega328p timer1`) and the RP2040's PWM "
                  "slices (`# timer rp2040 pwm`)");
      } else if (t.starts_with("pin")) {
        pin_name_ = std::string(trim(t.substr(3)));
        if (!pwm_channel(pin_name_)) fail(1, fmt::format("pin '{}' is not an RP2040 GPIO (GPIO0 … GPIO29) or PWM channel (PWM0A … PWM7B)", pin_name_));
      }
      return;
    }
    if (t != "cycle,register,value") fail(1, "expected the `cycle,register,value` header row");
    if (clock_ == 0) fail(1, "the header has no `# clock_hz` line");
    if (!pin_name_.empty() && !rp2040_) fail(1, "`# pin` names an RP2040 pin: the trace needs `# timer rp2040 pwm`");
    body_ = true;
    auto edge_of = [this](std::uint64_t cycle, int level) { edge(cycle, level); };
    if (rp2040_) {
      if (pin_name_.empty()) pin_name_ = "GPIO0";
      pwm_.emplace(*pwm_channel(pin_name_), edge_of);
    } else {
      pin_name_ = "OC1A";
      avr_.emplace(kOC1A, edge_of);
    }
    CaptureHeader h;
    h.format = "timer-trace";
    h.timescale = Timescale{static_cast<Femtos>(1'000'000'000'000'000ull / clock_)};
    VarInfo pin;
    pin.id = pin_name_;
    pin.type = "wire";
    pin.name = pin.path = pin_name_;
    pin.signal = 0;
    h.vars.push_back(pin);
    for (std::size_t i = 0; i < signals_.size(); ++i) {
      VarInfo v;
      v.id = v.name = v.path = signals_[i];
      v.type = "reg";
      v.width = 8;
      v.signal = static_cast<std::uint32_t>(i + 1);
      h.vars.push_back(v);
    }
    h.signal_count = static_cast<std::uint32_t>(h.vars.size());
    auto probes = sink_.on_header(h);
    if (probes.empty()) {
      done_ = true;
      return;
    }
    signal_probe_.assign(signals_.size(), -1);
    for (std::size_t k = 0; k < probes.size(); ++k) {
      if (probes[k].bit >= 0) fail(0, "select whole registers from a timer trace");
      if (probes[k].signal == 0) pin_probe_ = static_cast<int>(k);
      else signal_probe_[probes[k].signal - 1] = static_cast<int>(k);
    }
    sink_.on_start(0);
    if (avr_) avr_->reset(0);
    else pwm_->reset(0);
  }

  void run_until(std::uint64_t cycle) {
    if (avr_) avr_->run_until(cycle);
    else if (pwm_) pwm_->run_until(cycle);
  }

  std::string file_;
  CaptureSink& sink_;
  // the pin the writes draw: the ATmega's OC1A, or one RP2040 PWM channel (`# timer rp2040 pwm`)
  std::optional<TimerPin> avr_;
  std::optional<PwmPin> pwm_;
  bool rp2040_ = false;
  std::string pin_name_;  // `# pin GPIO0` (the RP2040's; GPIO0 unless given)
  std::string tail_;
  std::uint32_t line_ = 0, write_line_ = 0;
  bool body_ = false, done_ = false;
  std::uint64_t clock_ = 0, last_ = 0;
  std::vector<std::string> signals_;
  std::vector<int> signal_probe_;
  int pin_probe_ = -1;
};

}  // namespace

bool looks_like_timer_trace(std::string_view head) { return head.starts_with("# servoscope timer-trace"); }

std::unique_ptr<Reader> make_timer_trace_reader(std::string file, CaptureSink& sink, Warnings& warnings) {
  return std::make_unique<TimerTraceReader>(std::move(file), sink, warnings);
}

}  // namespace servoscope
