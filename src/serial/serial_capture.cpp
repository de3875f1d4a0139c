#include "servoscope/serial/serial_capture.hpp"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "servoscope/base/text.hpp"
#include "servoscope/read/formats.hpp"
#include "servoscope/read/signal_select.hpp"

namespace servoscope {

namespace {

class SerialPipeline final : public CaptureSink, public ByteSink, public dxl::PacketSink {
 public:
  SerialPipeline(const std::string& file, const SerialOptions& o, SerialListener& l, SerialCapture& r)
      : file_(file), o_(o), l_(l), r_(r) {}

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    r_.timescale = h.timescale;
    // the line, or (an 8-bit signal) the bytes a firmware wrote to its USART
    SignalChoice c;
    bool bytes = false;
    try {
      c = select_signal(h, file_, o_.signal);
    } catch (const InputError&) {
      // no line named and none to take: a USART data register simavr traced (UDR0, UDR)
      const std::string query = o_.signal.empty() ? usart_register(h) : o_.signal;
      if (query.empty()) throw;
      c = select_value(h, file_, query);
      for (const auto& v : h.vars)
        if (v.signal == c.probe.signal && v.width != 8)
          throw InputError({file_, v.line, 0},
                           fmt::format("{} is {} bits wide: a serial line is one bit, a USART data register eight",
                                       c.display, v.width));
      bytes = true;
    }
    r_.signal = c.display;
    r_.register_trace = bytes;
    const double baud = o_.baud > 0 ? o_.baud : bytes ? 1e6 : 0;
    bit_ = baud > 0 ? 1.0 / baud / h.timescale.tick_seconds() : 0;
    r_.baud = baud;
    if (!bytes) {
      if (bit_ == 0 && !o_.state_signal.empty())
        throw InputError({file_, 0, 0}, "give the baud (--baud, or the spec's [dynamixel].baud) to read states beside the "
                                        "line: each byte is matched to the state as it is read");
      uart_.emplace(bit_, *this, 0, longest_bit(h.timescale));
    }
    if (!o_.state_signal.empty()) state_ = 0;
    std::vector<Probe> probes{c.probe};
    if (!o_.rx.empty()) {  // the servo's side on a line of its own
      if (bytes) throw InputError({file_, 0, 0}, "--rx is a second line; a USART data register trace has no servo side");
      const SignalChoice rx = select_signal(h, file_, o_.rx);
      r_.rx_signal = rx.display;
      probes.push_back(rx.probe);
      uart2_.emplace(bit_, *this, 1, longest_bit(h.timescale));
    }
    state_probe_ = probes.size();
    if (!o_.state_signal.empty()) probes.push_back(select_value(h, file_, o_.state_signal).probe);
    return probes;
  }

  // The one 8-bit signal named as an AVR USART's data register, or "".
  static std::string usart_register(const CaptureHeader& h) {
    std::string found;
    for (const auto& v : h.vars) {
      const std::string_view n = v.name;
      const bool udr = iequals(n, "UDR") || (n.size() == 4 && istarts_with(n, "UDR") && std::isdigit(static_cast<unsigned char>(n[3])));
      if (!udr || v.width != 8) continue;
      if (!found.empty() && found != v.path) return "";  // two USARTs: the user says which
      found = v.path;
    }
    return found;
  }

  void on_start(Tick start) override { r_.start = start; }
  void on_resolution(Femtos f) override { r_.resolution = f; }
  void on_levels(std::size_t probe, const AnalogLevels& l) override {
    if (probe < state_probe_ && !l.bimodal)  // either line's (the state signal is digital)
      r_.doubts.push_back(fmt::format(
          "levels: {}the amplitude histogram has no two clear modes (separability {:.2f}, a clean line gives above {:.2f}): "
          "the bits were read at a reference that may not be between a line's two levels",
          on_line(probe), l.separability, kBimodal));
  }
  void on_edge_metrics(std::size_t probe, const EdgeMetrics& m) override {
    if (probe >= state_probe_ || m.transition < 0) return;
    if (!m.resolved) {  // within one sample: its bound, not its time
      coarse_[probe] = std::max(coarse_[probe], m.transition);
      return;
    }
    transitions_[probe] += static_cast<double>(m.transition);
    ++edges_[probe];
  }
  void on_doubt(std::string_view figure, const std::string& reason, std::uint32_t line) override {
    r_.doubts.push_back(line ? fmt::format("{}: {} (line {})", figure, reason, line) : fmt::format("{}: {}", figure, reason));
  }

  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    if (!started_) start_listening();
    if (uart_) uart_->advance(t);
    if (uart2_) uart2_->advance(t);
    if (probe == state_probe_) {
      const int s = v.known ? static_cast<int>(v.bits & 0xFF) : -1;
      if (s != state_) {
        state_ = s;
        l_.on_state(t, s);
      }
      return;
    }
    if (uart_) {
      (probe == 1 && uart2_ ? *uart2_ : *uart_).level(t, v, line);
      return;
    }
    if (!v.known) return;
    // a byte written to the data register goes out when the one before it
    // has left the shift register: its wire time rebuilt from the baud
    UartByte b;
    b.start = std::max(t, wire_free_);
    const Tick frame = static_cast<Tick>(std::llround(10 * bit_));
    // bytes written faster than the line carries them queue up: past the
    // latest instant a capture holds, their wire times would overflow
    if (b.start > kMaxTick - frame)
      throw InputError({file_, line, 0}, fmt::format("the data register is written faster than {:.0f} bd carries "
                                                     "it: its bytes queue past the latest time servoscope holds",
                                                     r_.baud));
    b.end = b.start + frame;
    wire_free_ = b.end;
    b.value = static_cast<std::uint8_t>(v.bits);
    b.line = line;
    on_byte(b);
  }

  void on_end(Tick start, Tick end) override {
    if (!started_) start_listening();
    r_.start = start;
    r_.end = end;
    if (uart_) {
      uart_->finish(end);
      r_.timing = uart_->timing();
      if (uart2_) {  // both sides' bytes show the bit time
        uart2_->finish(end);
        const BitTiming& b = uart2_->timing();
        if (b.bytes) {
          if (!r_.timing.bytes || b.min < r_.timing.min) r_.timing.min = b.min;
          if (!r_.timing.bytes || b.max > r_.timing.max) r_.timing.max = b.max;
          r_.timing.sum += b.sum;
          r_.timing.bytes += b.bytes;
        }
      }
      if (uart_->bit_ticks() > 0) r_.baud = 1.0 / r_.timescale.seconds_f(uart_->bit_ticks());
      r_.baud_measured = uart_->measured();
    } else {
      r_.baud = 1.0 / r_.timescale.seconds_f(bit_);
    }
    parser(0).finish();
    if (uart2_) parser(1).finish();
    for (std::size_t k = 0; k < 2; ++k) {
      const std::optional<UartDecoder>& u = k ? uart2_ : uart_;
      if (!u || !u->low_to_end()) continue;
      const auto& low = *u->low_to_end();
      r_.warnings.add({file_, low.line, 0},
                      fmt::format("{} fell at {:.7f} s and stayed low to the capture's end, {:.3f} ms later: the bus "
                                  "released or powered down, not read as a byte (a byte's low stop bit would be a "
                                  "collision)", k ? r_.rx_signal : r_.signal, r_.timescale.seconds(low.at),
                                  1e3 * r_.timescale.seconds(end - low.at)));
    }
    // a bit is sampled at its centre: an edge that takes a good part of a
    // bit to settle leaves the centre's level to chance. Each line on its
    // own: a slow line averaged with a fast one was not said at all.
    const double bit = uart_ && uart_->bit_ticks() > 0 ? uart_->bit_ticks() : bit_;
    for (std::size_t k = 0; k < 2; ++k) {
      const double mean = edges_[k] ? transitions_[k] / static_cast<double>(edges_[k]) : 0;
      if (bit > 0 && mean > kSlowEdge * bit)
        r_.doubts.push_back(fmt::format("edges: {}a 10–90 % transition takes {:.0f} % of a bit on average, so a bit's "
                                        "centre may fall on an edge", on_line(k), 100 * mean / bit));
      else if (bit > 0 && static_cast<double>(coarse_[k]) > kSlowEdge * bit)
        r_.doubts.push_back(fmt::format("edges: {}the samples lie {:.0f} % of a bit apart, and an edge within one of "
                                        "them cannot be placed finer: a bit's centre may fall on an edge",
                                        on_line(k), 100 * static_cast<double>(coarse_[k]) / bit));
    }
  }
  // "on RX, " where a line each side was read (the doubt names its line)
  std::string on_line(std::size_t probe) const {
    return uart2_ ? fmt::format("on {}, ", probe ? r_.rx_signal : r_.signal) : std::string();
  }
  static constexpr double kSlowEdge = 0.3;  // a transition beyond 30 % of a bit

  void on_byte(const UartByte& b) override {
    ++r_.bytes;
    r_.framing_errors += b.framing_error;
    l_.on_byte(b);
    parser(b.lane).on_byte(b);
  }
  void on_glitch(Tick t, std::uint32_t line, int) override {
    ++r_.glitches;
    l_.on_glitch(t, line);
  }
  void on_packet(const dxl::Packet& packet) override {
    const dxl::Packet* pp = &packet;
    dxl::Packet answer;
    if (uart2_ && !packet.status) {  // a line each side: which READ a status answers
      last_read_ = packet.ok() && packet.code == dxl::read && packet.params.size() == 2 ? packet.params[0] : -1;
      last_id_ = packet.id;
    } else if (uart2_ && packet.id == last_id_ && last_read_ >= 0) {
      answer = packet;
      answer.read_address = last_read_;
      last_read_ = -1;
      pp = &answer;
    }
    const dxl::Packet& p = *pp;
    ++r_.packets;
    l_.on_packet(p, state_);
    goals_.clear();
    model_.apply(p, goals_);
    for (const auto& g : goals_) l_.on_goal(g, state_);
    if (auto pos = dxl::reported_position(p)) l_.on_present({p.end, p.id, *pos, p.line}, state_);
  }
  void on_stray(const UartByte& b) override {
    ++r_.strays;
    l_.on_stray(b);
  }

 private:
  // The longest bit a line's edges may teach: 300 bd's, the slowest --baud
  // takes (a learnt bit of 10^17 ticks had overflowed the packet gap's 160).
  static double longest_bit(Timescale ts) { return 1.0 / 300 / ts.tick_seconds(); }
  void start_listening() {
    started_ = true;
    l_.on_start(r_);
  }
  // One parser a line: with two, the line says the direction.
  dxl::PacketParser& parser(int lane) {
    auto& parser_ = parsers_[static_cast<std::size_t>(lane)];
    if (!parser_) {
      // the bit time may only now be known (measured from the line)
      const double bit = uart_ && uart_->bit_ticks() > 0 ? uart_->bit_ticks() : bit_;
      if (bit > 0) r_.baud = 1.0 / r_.timescale.seconds_f(bit);  // measured: known from the first byte on
      dxl::ParserOptions po;
      po.gap = o_.gap > 0 ? r_.timescale.ceil_ticks(o_.gap) : static_cast<Tick>(std::ceil(160 * bit));
      po.response_window = r_.timescale.ceil_ticks(o_.response_window);
      po.direction = uart2_ ? (lane == 0 ? 1 : 2) : 0;
      parser_.emplace(*this, po);
    }
    return *parser_;
  }

  const std::string& file_;
  const SerialOptions& o_;
  SerialListener& l_;
  SerialCapture& r_;
  double bit_ = 0;
  std::optional<UartDecoder> uart_, uart2_;  // the line (the controller's, with --rx), the servo's
  std::array<std::optional<dxl::PacketParser>, 2> parsers_;
  std::size_t state_probe_ = 1;
  int last_read_ = -1, last_id_ = -1;  // with --rx: the last instruction's READ address and ID
  dxl::ServoModel model_;
  std::vector<dxl::GoalWrite> goals_;
  Tick wire_free_ = 0;
  std::array<double, 2> transitions_{};  // each line's 10–90 % times, added
  std::array<Tick, 2> coarse_{};         // each line's longest interval holding a whole edge (unresolved)
  std::array<std::uint64_t, 2> edges_{};
  int state_ = -1;
  bool started_ = false;
};

}  // namespace

SerialCapture read_serial(const std::string& file, const SerialOptions& options, SerialListener& listener) {
  SerialCapture r;
  r.file = capture_name(file);
  SerialPipeline pipeline(file, options, listener, r);
  r.format = options.source ? read_capture(*options.source, file, options.format, pipeline, r.warnings, options.analog)
                            : read_capture(file, options.format, pipeline, r.warnings, options.analog);
  return r;
}

}  // namespace servoscope
