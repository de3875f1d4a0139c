#include "servoscope/rp2040/pwm.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace servoscope {
namespace {

bool iprefix(std::string_view s, std::string_view p) {
  if (s.size() < p.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(s[i])) != p[i]) return false;
  return true;
}

// a decimal number of 1 or 2 digits, the whole of `s`; -1 if not
int small_number(std::string_view s) {
  if (s.empty() || s.size() > 2 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) return -1;
  return std::stoi(std::string(s));
}

constexpr std::string_view kSliceRegs[] = {"CSR", "DIV", "CTR", "CC", "TOP"};
constexpr std::string_view kBlockRegs[] = {"EN", "INTR", "INTE", "INTF", "INTS"};

}  // namespace

bool pwm_namespace(std::string_view name) { return iprefix(name, "PWM_"); }

std::optional<PwmRegister> pwm_register(std::string_view name) {
  if (!pwm_namespace(name)) return std::nullopt;
  std::string rest(name.substr(4));
  for (char& c : rest) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (std::size_t i = 0; i < std::size(kBlockRegs); ++i)
    if (rest == kBlockRegs[i]) return PwmRegister{-1, static_cast<PwmReg>(static_cast<int>(PwmReg::en) + static_cast<int>(i))};
  // CHn_REG, n 0 … 7
  if (rest.size() < 6 || rest.compare(0, 2, "CH") != 0 || rest[3] != '_' || rest[2] < '0' || rest[2] > '7') return std::nullopt;
  const std::string_view reg = std::string_view(rest).substr(4);
  for (std::size_t i = 0; i < std::size(kSliceRegs); ++i)
    if (reg == kSliceRegs[i]) return PwmRegister{rest[2] - '0', static_cast<PwmReg>(i)};
  return std::nullopt;
}

std::string pwm_register_name(int slice, PwmReg reg) {
  const auto r = static_cast<std::size_t>(reg);
  if (slice < 0) return "PWM_" + std::string(kBlockRegs[r - static_cast<std::size_t>(PwmReg::en)]);
  return "PWM_CH" + std::to_string(slice) + "_" + std::string(kSliceRegs[r]);
}

std::string PwmChannel::name() const { return "PWM" + std::to_string(slice) + (ch ? "B" : "A"); }

int gpio_number(std::string_view name) {
  if (!iprefix(name, "GPIO")) return -1;
  const int n = small_number(name.substr(4));
  return n >= 0 && n <= 29 ? n : -1;
}

std::optional<PwmChannel> pwm_channel(std::string_view name) {
  if (const int g = gpio_number(name); g >= 0) return PwmChannel{(g / 2) % 8, g % 2};
  if (!iprefix(name, "PWM") || name.size() != 5 || name[3] < '0' || name[3] > '7') return std::nullopt;
  const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(name[4])));
  if (c != 'A' && c != 'B') return std::nullopt;
  return PwmChannel{name[3] - '0', c == 'B'};
}

int PwmPin::level() const {
  const bool high = ctr_ < cc_[ch_.ch];
  const bool inv = regs_.csr & (ch_.ch ? PwmSliceRegs::kBInv : PwmSliceRegs::kAInv);
  return (high != inv) ? 1 : 0;
}

void PwmPin::set_pin(std::uint64_t cycle, int level) {
  if (level == pin_) return;
  if (!budget_.spend(cycle)) return;
  pin_ = level;
  edge_(cycle, level);
}

// Counts from here until the next one that may change the pin or latch the
// buffers (the wrap, phase correct's turns); the counts between change nothing.
std::uint32_t PwmPin::counts_to_next_change() const {
  const std::uint32_t cc = cc_[ch_.ch];
  if (!regs_.phase_correct()) {
    const std::uint32_t wrap = (ctr_ <= top_ ? top_ : 0xffffu) - ctr_ + 1;
    return ctr_ < cc ? std::min(cc - ctr_, wrap) : wrap;
  }
  if (up_) {
    if (ctr_ >= top_) return 1;
    const std::uint32_t turn = top_ - ctr_ + 1;  // the TOP → TOP step
    return ctr_ < cc ? std::min(cc - ctr_, turn) : turn;
  }
  const std::uint32_t bottom = ctr_ + 1;  // the 0 → 0 step
  return cc >= 1 && ctr_ >= cc ? std::min(ctr_ - (cc - 1), bottom) : bottom;
}

void PwmPin::count(std::uint64_t cycle) {
  if (!regs_.phase_correct()) {
    if (ctr_ == top_ || ctr_ == 0xffffu) {
      ctr_ = 0;
      ++wraps_;
      latch();
    } else {
      ++ctr_;
    }
  } else if (up_) {
    if (ctr_ >= top_) {
      up_ = false;  // TOP, then TOP again counting down
      ctr_ = top_;
    } else {
      ++ctr_;
    }
  } else if (ctr_ == 0) {
    up_ = true;  // 0, then 0 again counting up: the buffers latch here
    ++wraps_;
    latch();
  } else {
    --ctr_;
  }
  set_pin(cycle, level());
}

void PwmPin::run_until(std::uint64_t cycle) {
  if (cycle < now_) return;
  now_ = cycle;
  if (gated_ || budget_.exhausted()) return;
  while (regs_.enabled() && !budget_.exhausted()) {
    // the last count at or before `cycle`: n·div16/16 ≤ cycle − origin
    const std::uint64_t last = ((cycle - origin_) * 16 + 15) / regs_.div16();
    if (last <= counted_) break;
    if (skip_) {  // PH_RET: this count is not made
      skip_ = false;
      ++counted_;
      continue;
    }
    const std::uint32_t cc = cc_[ch_.ch];
    const bool buffered = (regs_.top & 0xffffu) != top_ || (regs_.cc & 0xffffu) != cc_[0] || (regs_.cc >> 16) != cc_[1];
    if (!buffered && ctr_ <= top_ && (cc == 0 || cc > top_)) {
      // the level holds (0 % or 100 %) and no latch can change it: the
      // counter moves on to `cycle` in one step
      const std::uint64_t m = last - counted_;
      if (!regs_.phase_correct()) {
        wraps_ += (ctr_ + m) / (std::uint64_t{top_} + 1);
        ctr_ = static_cast<std::uint32_t>((ctr_ + m) % (std::uint64_t{top_} + 1));
      } else {
        const std::uint64_t period = 2 * (std::uint64_t{top_} + 1);
        const std::uint64_t at = (up_ ? ctr_ : 2 * std::uint64_t{top_} + 1 - ctr_) + m;
        wraps_ += at / period;
        const std::uint64_t pos = at % period;
        up_ = pos <= top_;
        ctr_ = static_cast<std::uint32_t>(up_ ? pos : 2 * std::uint64_t{top_} + 1 - pos);
      }
      counted_ = last;
      break;
    }
    const std::uint32_t k = counts_to_next_change();
    const std::uint64_t m = std::min<std::uint64_t>(k - 1, last - counted_);
    // the counts before the next change move the counter alone
    ctr_ = regs_.phase_correct() && !up_ ? ctr_ - static_cast<std::uint32_t>(m) : ctr_ + static_cast<std::uint32_t>(m);
    counted_ += m;
    if (counted_ == last) break;
    ++counted_;
    count(count_cycle(counted_));
  }
}

void PwmPin::write(std::uint64_t cycle, PwmReg r, std::uint32_t v) {
  run_until(cycle);
  const bool was = regs_.enabled();
  switch (r) {
    case PwmReg::en:  // the alias of CSR.EN: one bit for both
      v = (regs_.csr & ~PwmSliceRegs::kEn) | ((v >> ch_.slice) & 1u);
      [[fallthrough]];
    case PwmReg::csr: {
      const std::uint32_t old = regs_.csr;
      const std::uint32_t strobes = r == PwmReg::csr ? v & (PwmSliceRegs::kPhAdv | PwmSliceRegs::kPhRet) : 0;
      const bool phase = regs_.phase_correct();
      regs_.csr = v & ~(PwmSliceRegs::kPhAdv | PwmSliceRegs::kPhRet);
      if (regs_.divmode() != 0) {
        gated_ = true;  // counting on the B pin's input: not the registers' to say
        return;
      }
      if (phase != regs_.phase_correct()) up_ = true;
      if (!was && regs_.enabled()) {
        restart_divider(cycle);
        latch();  // (written while stopped: latched already; once more is harmless)
      }
      if (!regs_.enabled()) skip_ = false;
      if (strobes & PwmSliceRegs::kPhAdv) count(cycle);  // one count now, running or not
      if ((strobes & PwmSliceRegs::kPhRet) && regs_.enabled()) skip_ = true;
      // a start (with CC latched while stopped) or an inversion shows at
      // once; stopped, the pin holds its level
      if ((!was && regs_.enabled()) || ((old ^ regs_.csr) & (PwmSliceRegs::kAInv | PwmSliceRegs::kBInv)))
        set_pin(cycle, level());
      return;
    }
    case PwmReg::div:
      regs_.div = v;
      restart_divider(cycle);  // (the divider's phase within a count is not traced)
      return;
    case PwmReg::ctr:
      regs_.ctr = v;
      ctr_ = v & 0xffffu;
      return;
    case PwmReg::cc:
    case PwmReg::top:
      (r == PwmReg::cc ? regs_.cc : regs_.top) = v;
      if (!regs_.enabled()) latch();  // stopped: the buffers take the write at once (pico-sdk's pwm_set_wrap)
      return;
    default:
      return;  // the interrupt registers: nothing of the pin
  }
}

}  // namespace servoscope
