#include "servoscope/serial/uart.hpp"

#include <algorithm>
#include <cmath>

namespace servoscope {

void BitTiming::add(double bit) {
  if (bytes == 0 || bit < min) min = bit;
  if (bytes == 0 || bit > max) max = bit;
  sum += bit;
  ++bytes;
}

UartDecoder::UartDecoder(double bit_ticks, ByteSink& sink, int lane, double longest_bit)
    : bit_(bit_ticks > 0 ? std::min(bit_ticks, kLongestBit) : 0),
      longest_(std::min(longest_bit, kLongestBit)),
      sink_(sink),
      lane_(lane),
      learn_(bit_ticks <= 0) {}

void UartDecoder::level(Tick t, Value v, std::uint32_t line) {
  if (learn_ && bit_ == 0) {
    held_.push_back({t, v, line});
    if (held_.size() >= kLearnEdges) learn();
    return;
  }
  apply(t, v, line);
}

// The bit time from the held edges: every run between two edges of a byte
// lasts a whole number of bits. Each short run is tried as the bit: the one
// that leaves the runs of up to a dozen bits closest to whole numbers wins,
// the longest of those that fit (half a bit fits as well as a bit, since
// every run is a whole number of halves; a glitch's debris — runs of a third
// or two thirds of a bit where two drivers overlap — fits nothing). Then it
// is refined over every run close to a whole one to nine bits (longer runs,
// and runs a fraction of a bit off, hold idle line).
void UartDecoder::learn() {
  std::vector<Tick> runs;
  runs.reserve(held_.size());
  for (std::size_t i = 1; i < held_.size(); ++i)
    if (held_[i].v.known && held_[i - 1].v.known && ((held_[i].v.bits ^ held_[i - 1].v.bits) & 1u) &&
        held_[i].t > held_[i - 1].t)
      runs.push_back(held_[i].t - held_[i - 1].t);
  if (!runs.empty()) {
    std::vector<Tick> sorted = runs;
    std::sort(sorted.begin(), sorted.end());
    // the candidates: the distinct run lengths of the shortest fifth, at most 64 of them
    std::vector<Tick> candidates;
    const std::size_t fifth = sorted.size() / 5 + 1;
    for (std::size_t i = 0; i < fifth && i < sorted.size(); i += std::max<std::size_t>(1, fifth / 64))
      if (candidates.empty() || sorted[i] != candidates.back()) candidates.push_back(sorted[i]);
    auto misfit = [&](double c) {  // the mean distance of the runs from whole multiples of c
      double sum = 0;
      std::size_t n = 0;
      for (const Tick r : runs) {
        const double x = static_cast<double>(r) / c;
        if (x > 12.5) continue;
        sum += x < 0.5 ? 0.5 : std::fabs(x - std::round(x));
        ++n;
      }
      return n ? sum / static_cast<double>(n) : 1.0;
    };
    double best = 1;
    std::vector<double> fit(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) best = std::min(best, fit[i] = misfit(static_cast<double>(candidates[i])));
    Tick shortest = candidates.front();
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (fit[i] <= best + 0.03) shortest = std::max(shortest, candidates[i]);
    double ticks = 0, bits = 0;
    for (const Tick r : runs) {
      const double x = static_cast<double>(r) / static_cast<double>(shortest), k = std::round(x);
      if (k >= 1 && k <= 9 && std::fabs(x - k) < 0.2) {  // not a pause between bytes
        ticks += static_cast<double>(r);
        bits += k;
      }
    }
    bit_ = bits > 0 ? ticks / bits : static_cast<double>(shortest);
    // runs of minutes are no UART's bits (and 160 of them would pass a Tick):
    // not learnt, so the line stays undecoded and the summary says so
    if (bit_ > longest_) bit_ = 0;
  }
  std::vector<Change> held;
  held.swap(held_);
  if (bit_ > 0)
    for (const auto& c : held) apply(c.t, c.v, c.line);
}

void UartDecoder::sample_until(Tick t) {
  while (state_ == State::frame) {
    const double centre = static_cast<double>(start_) + (next_bit_ + 0.5) * bit_;
    if (centre >= static_cast<double>(t)) return;
    if (next_bit_ == 0) {
      if (high_) {  // high again at the start bit's centre: no start bit
        sink_.on_glitch(start_, start_line_, lane_);
        state_ = State::idle;
        return;
      }
    } else if (next_bit_ <= 8) {
      if (high_) value_ = static_cast<std::uint8_t>(value_ | (1u << (next_bit_ - 1)));
    } else {
      UartByte b;
      b.start = start_;
      b.end = start_ + static_cast<Tick>(std::llround(10 * bit_));
      b.value = value_;
      b.framing_error = !high_;
      b.line = start_line_;
      b.lane = lane_;
      if (last_edge_ > start_) {
        const double span = static_cast<double>(last_edge_ - start_);
        const double k = std::round(span / bit_);
        if (k >= 1) timing_.add(span / k);
      }
      state_ = high_ ? State::idle : State::wait_high;
      if (b.framing_error && b.value == 0 && last_edge_ == start_) {
        held_low_ = b;  // low all along: does the line rise again?
        return;
      }
      ++bytes_;
      sink_.on_byte(b);
      return;
    }
    ++next_bit_;
  }
}

void UartDecoder::apply(Tick t, Value v, std::uint32_t line) {
  sample_until(t);
  if (!v.known) {  // x or z: no edge can be trusted across it; a frame in progress is lost
    give_held_low();  // a low frame ended by x: a byte with a low stop bit, as it was sampled
    state_ = State::unknown;
    return;
  }
  const bool high = (v.bits & 1u) != 0;
  if (state_ == State::unknown) {  // a line first seen low may be mid-byte: wait for the idle level
    high_ = high;
    if (high) state_ = State::idle;
    return;
  }
  if (high == high_) return;  // a value re-stated, no edge
  high_ = high;
  switch (state_) {
    case State::idle:
      if (!high) {
        state_ = State::frame;
        start_ = last_edge_ = t;
        start_line_ = line;
        next_bit_ = 0;
        value_ = 0;
      }
      break;
    case State::frame:
      last_edge_ = t;
      break;
    case State::wait_high:
      if (high) {
        state_ = State::idle;
        give_held_low();  // it rose: the frame was a byte of 0 with a low stop bit after all
      }
      break;
    case State::unknown:
      break;
  }
}

void UartDecoder::give_held_low() {
  if (!held_low_) return;
  ++bytes_;
  sink_.on_byte(*held_low_);
  held_low_.reset();
}

void UartDecoder::finish(Tick end) {
  if (learn_ && bit_ == 0) learn();
  if (bit_ > 0) sample_until(end + 1);  // a byte whose stop bit the capture does not hold is not given
  if (held_low_) low_to_end_ = LowToEnd{held_low_->start, held_low_->line};
  held_low_.reset();
}

}  // namespace servoscope
