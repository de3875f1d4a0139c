// The RP2040's PWM block (datasheet §4.5) as firmware writes it, and one
// channel's pin, cycle by cycle, from those writes: what the real chip puts
// on a GPIO whose function is PWM. It is the RP2040's counterpart of the
// AVR's TimerPin (avr/timer_pin.hpp), used the same way: to judge an
// emulator's pin (register-mismatch) and to rebuild the chip's pin.
//
// The registers go by the datasheet's names with the prefix PWM_, as the
// harness emulators/rp2040.mjs writes them: PWM_CH0_CSR, PWM_CH0_DIV,
// PWM_CH0_CTR, PWM_CH0_CC, PWM_CH0_TOP … PWM_CH7_*, PWM_EN, and the
// interrupt registers PWM_INTR, PWM_INTE, PWM_INTF, PWM_INTS (which say
// nothing of a pin).
//
// What is modelled, and from where:
//   counter   16 bits, one count per enable of the clock divider. Trailing
//             edge (CSR.PH_CORRECT = 0): 0 … TOP, then 0 again, TOP + 1
//             counts a period. Phase correct: 0 … TOP, then TOP … 0, so a
//             period of 2 (TOP + 1) counts (the output frequency halves).
//   output    A is high while the counter is below CC.A (bits 15:0), B
//             below CC.B (31:16): CC = 0 is 0 %, CC = TOP + 1 is 100 %,
//             without a glitch (§4.5.2.2). CSR.A_INV / B_INV invert it.
//   buffers   CC and TOP are double-buffered: latched when the counter
//             wraps to 0 (trailing edge), or at the 0 → 0 step where it
//             turns from counting down to up (phase correct); at once while
//             the slice is stopped (pico-sdk's pwm_set_wrap).
//   divider   DIV.INT (bits 11:4) + DIV.FRAC (3:0) / 16 cycles of clk_sys
//             per count, the fraction by a first-order sigma-delta: each
//             division period carries FRAC into a running total and is one
//             cycle longer whenever the total wraps through 16, so count n
//             falls n·INT + ⌊n·FRAC/16⌋ cycles after the divider started.
//             DIV.INT = 0 divides by 256: the datasheet's divider "slows the
//             count rate by up to a factor of 256", which 8 integer bits
//             reach only that way (rp2040js reads it so too).
//   EN        CSR.EN, or its alias bit in PWM_EN (one register bit for
//             both). Stopped, the counter halts and the pin holds its level
//             (pico-sdk: pwm_set_enabled); started, it resumes where it was.
//   PH_ADV    one count now, the pin moving as if running; PH_RET: the next
//             count skipped (while running). Both are strobes.
//   DIVMODE   free-running only. Gated by the B pin (1) or counting its
//             edges (2, 3), the count depends on an input the registers do
//             not hold: the model stops, and says so (gated()).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_RP2040
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "servoscope/base/change_budget.hpp"

namespace servoscope {

enum class PwmReg : std::uint8_t { csr, div, ctr, cc, top, en, intr, inte, intf, ints };

// A register of the PWM block, by name: "PWM_CH3_CC" is {3, cc}; "PWM_EN" {-1, en}.
struct PwmRegister {
  int slice = -1;  // -1: the block's own (EN, INTR…)
  PwmReg reg = PwmReg::en;
  bool operator==(const PwmRegister&) const = default;
};
std::optional<PwmRegister> pwm_register(std::string_view name);
std::string pwm_register_name(int slice, PwmReg reg);
// A name in the PWM block's namespace (PWM_…), known or not: an unknown one
// is worth a warning, not silence.
bool pwm_namespace(std::string_view name);

// One output of one slice: PWM4A is {4, 0}. GPIO n drives slice (n / 2) mod 8,
// channel A for even n and B for odd (datasheet table 525: GPIO16 is 0A again).
struct PwmChannel {
  int slice = 0;
  int ch = 0;  // 0 = A, 1 = B
  std::string name() const;
  bool operator==(const PwmChannel&) const = default;
};
// "PWM4A", "pwm0b", or "GPIO9" (0 … 29); nullopt for anything else.
std::optional<PwmChannel> pwm_channel(std::string_view name);
// The GPIO number of a name "GPIOn" (0 … 29), or -1.
int gpio_number(std::string_view name);

// The five registers of one slice, as last written.
struct PwmSliceRegs {
  std::uint32_t csr = 0, div = 0x10, ctr = 0, cc = 0, top = 0xffff;  // reset values, §4.5.3
  static constexpr std::uint32_t kEn = 1u << 0, kPhCorrect = 1u << 1, kAInv = 1u << 2, kBInv = 1u << 3,
                                 kPhRet = 1u << 6, kPhAdv = 1u << 7;
  bool enabled() const { return csr & kEn; }
  bool phase_correct() const { return csr & kPhCorrect; }
  int divmode() const { return static_cast<int>((csr >> 4) & 3u); }
  unsigned div_int() const { return (div >> 4) & 0xffu; }
  unsigned div_frac() const { return div & 0xfu; }
  // clk_sys cycles per count, in sixteenths: INT·16 + FRAC (INT = 0 is 256).
  std::uint32_t div16() const { return (div_int() == 0 ? 256u : div_int()) * 16u + div_frac(); }
};

class PwmPin {
 public:
  // The model's budget of pin changes (base/change_budget.hpp): past the
  // free ones, one per 65 536 cycles (a 50 Hz servo changes its pin once per
  // 10 ms, 1.25 M cycles of 125 MHz).
  static constexpr std::uint64_t kCyclesPerChange = 1u << 16;
  using Edge = std::function<void(std::uint64_t cycle, int level)>;
  PwmPin(PwmChannel ch, Edge e) : ch_(ch), edge_(std::move(e)) {}
  // The pin's level out of reset (low: CC = 0), before any write.
  void reset(std::uint64_t cycle) { set_pin(cycle, level()); }
  // A write of this slice's register `r` (or PWM_EN: `r` = en, the block's
  // bits), in time order. The pin is run up to `cycle` first.
  void write(std::uint64_t cycle, PwmReg r, std::uint32_t v);
  void run_until(std::uint64_t cycle);

  const PwmSliceRegs& regs() const { return regs_; }
  PwmChannel channel() const { return ch_; }
  bool running() const { return regs_.enabled() && !gated_; }
  bool gated() const { return gated_; }  // DIVMODE not free-running: the model stopped
  bool exhausted() const { return budget_.exhausted(); }
  const ChangeBudget& budget() const { return budget_; }
  // clk_sys cycles per count now, rounded up (the tolerance of a comparison)
  std::uint32_t cycles_per_count() const { return (regs_.div16() + 15) / 16; }
  // The counter's latched TOP and CC in force (for messages and tests).
  std::uint32_t top() const { return top_; }
  std::uint32_t compare() const { return cc_[ch_.ch]; }
  std::uint32_t counter() const { return ctr_; }
  // Wraps so far (the 0 → 0 step in phase correct): each raises the
  // slice's INTR bit on the chip (§4.5.2.6), once a period.
  std::uint64_t wraps() const { return wraps_; }

 private:
  // the cycle of count `n` since the divider started at `origin_`
  std::uint64_t count_cycle(std::uint64_t n) const {
    const std::uint64_t d = regs_.div16();
    return origin_ + (n * d) / 16;
  }
  int level() const;
  void count(std::uint64_t cycle);              // one count at `cycle`: the counter, latches, the pin
  std::uint32_t counts_to_next_change() const;  // from here, counts until the pin may change (≥ 1)
  void set_pin(std::uint64_t cycle, int level);
  void restart_divider(std::uint64_t cycle) {
    origin_ = cycle;
    counted_ = 0;
  }
  void latch() {
    top_ = regs_.top & 0xffffu;
    cc_[0] = regs_.cc & 0xffffu, cc_[1] = regs_.cc >> 16;
  }

  PwmChannel ch_;
  Edge edge_;
  PwmSliceRegs regs_;
  std::uint32_t top_ = 0xffff, cc_[2] = {0, 0};  // the latched copies in force
  std::uint32_t ctr_ = 0;        // the counter
  bool up_ = true;               // counting up (phase correct counts down too)
  std::uint64_t origin_ = 0;     // the cycle the divider (re)started
  std::uint64_t counted_ = 0;    // counts since origin_
  std::uint64_t now_ = 0;        // the model has been run to here
  bool gated_ = false, skip_ = false;  // DIVMODE ≠ 0; PH_RET's skipped count pending
  int pin_ = -1;
  std::uint64_t wraps_ = 0;
  ChangeBudget budget_{kCyclesPerChange};  // and the pin's changes so far
};

}  // namespace servoscope
