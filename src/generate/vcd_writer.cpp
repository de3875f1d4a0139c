#include "servoscope/generate/vcd_writer.hpp"

#include <fmt/format.h>

namespace servoscope {

std::pair<Timescale, std::int64_t> vcd_timescale_for(Femtos fs) {
  // the coarsest 1/10/100 × 10^k fs that divides the tick
  Femtos best = 1;
  for (Femtos unit = 1; unit <= 100'000'000'000'000'000; unit *= 10)
    if (fs % unit == 0) best = unit;
  // VCD magnitudes are 1, 10, 100 of s..fs: every power of ten is one of them
  return {Timescale{best}, fs / best};
}

VcdWriter::VcdWriter(std::FILE* out, Timescale capture, std::vector<Signal> signals, const std::string& comment)
    : out_(out), signals_(std::move(signals)), last_(signals_.size()), seen_(signals_.size(), false) {
  auto [ts, factor] = vcd_timescale_for(capture.fs_per_tick);
  factor_ = factor;
  fmt::print(out_, "$comment\n  {}\n$end\n$timescale {} $end\n$scope module servoscope $end\n", comment,
             ts.to_string());
  std::string open;  // the inner scope open now
  for (std::size_t i = 0; i < signals_.size(); ++i) {
    if (signals_[i].scope != open) {
      if (!open.empty()) fmt::print(out_, "$upscope $end\n");
      open = signals_[i].scope;
      if (!open.empty()) fmt::print(out_, "$scope module {} $end\n", open);
    }
    fmt::print(out_, "$var {} {} {} {} $end\n", signals_[i].real ? "real" : "wire", signals_[i].real ? 64 : signals_[i].width,
               static_cast<char>('!' + i), signals_[i].name);
  }
  if (!open.empty()) fmt::print(out_, "$upscope $end\n");
  fmt::print(out_, "$upscope $end\n$enddefinitions $end\n");
}

void VcdWriter::stamp(Tick t) {
  if (t == now_) return;
  now_ = t;
  fmt::print(out_, "#{}\n", t * factor_);
}

void VcdWriter::change(Tick t, std::size_t s, Value v) {
  if (!signals_[s].every_write && seen_[s] && last_[s].known == v.known && last_[s].bits == v.bits) return;
  seen_[s] = true;
  last_[s] = v;
  stamp(t < 0 ? 0 : t);
  const char id = static_cast<char>('!' + s);
  if (signals_[s].width == 1) {
    fmt::print(out_, "{}{}\n", v.known ? ((v.bits & 1) ? '1' : '0') : 'x', id);
    return;
  }
  std::string bits;
  for (int b = static_cast<int>(signals_[s].width) - 1; b >= 0; --b) bits += v.known ? ((v.bits >> b) & 1 ? '1' : '0') : 'x';
  fmt::print(out_, "b{} {}\n", bits, id);
}

void VcdWriter::change_real(Tick t, std::size_t s, double v) {
  stamp(t < 0 ? 0 : t);
  fmt::print(out_, "r{:.6f} {}\n", v, static_cast<char>('!' + s));
}

void VcdWriter::finish(Tick end) { stamp(end); }

}  // namespace servoscope
