#include "pieces_check.hpp"

#include <fmt/format.h>


#include "servoscope/read/formats.hpp"
#include "servoscope/read/pieces.hpp"

namespace fuzz {
namespace {

using namespace servoscope;

class LogSink final : public CaptureSink {
 public:
  std::string log;
  std::vector<Probe> on_header(const CaptureHeader& h) override {
    log += fmt::format("header {} {} {}\n", h.format, h.timescale.fs_per_tick, h.signal_count);
    std::vector<Probe> probes;
    // a CSV's first channel (its fast path reads one); each VCD signal
    // whole and its bit 0, so that one change feeds two probes
    for (std::uint32_t s = 0; s < h.signal_count && probes.size() < 64; ++s) {
      probes.push_back({s, -1});
      if (h.format == "vcd") probes.push_back({s, 0});
      else break;
    }
    return probes;
  }
  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    log += fmt::format("v {} {} {} {} {}\n", probe, t, v.bits, v.known, line);
  }
  void on_start(Tick t) override { log += fmt::format("start {}\n", t); }
  void on_resolution(Femtos f) override { log += fmt::format("resolution {}\n", f); }
  void on_edge_metrics(std::size_t probe, const EdgeMetrics& m) override {
    log += fmt::format("metrics {} {} {} {}\n", probe, m.rising, m.transition, m.overshoot);
  }
  void on_levels(std::size_t probe, const AnalogLevels& l) override {
    log += fmt::format("levels {} {} {} {} {} {} {} {} {} {} {}\n", probe, l.low, l.high, l.lower, l.mid, l.upper,
                       l.given, l.separability, l.bimodal, l.surveyed, l.late);
  }
  void on_doubt(std::string_view figure, const std::string& reason, std::uint32_t line) override {
    log += fmt::format("doubt {} {} {}\n", figure, line, reason);
  }
  void on_end(Tick s, Tick e) override { log += fmt::format("end {} {}\n", s, e); }
};


}  // namespace

std::string read_log(std::string_view input, std::string_view format, unsigned jobs, std::size_t piece_bytes,
                     std::size_t stream_chunk) {
  LogSink sink;
  Warnings warnings;
  try {
    if (jobs == 1) {
      MemorySource source(input, [stream_chunk] { return stream_chunk; });
      read_capture(source, "in", format, sink, warnings);
    } else {
      MemoryAccess in(input);
      const std::string f = format.empty() ? detect_format("in", input.substr(0, 64u << 10)) : std::string(format);
      auto reader = make_reader(f, "in", sink, warnings);
      read_in_pieces(in, 0, *reader, {jobs, 0, piece_bytes});
    }
  } catch (const InputError& e) {
    sink.log += fmt::format("error {}\n", e.what());
  }
  for (const Warning& w : warnings.list()) sink.log += w.to_string() + "\n";
  return sink.log;
}

std::string pieces_mismatch(std::string_view input, std::string_view format, unsigned jobs, std::size_t piece_bytes,
                            std::size_t stream_chunk) {
  const std::string d = first_difference(read_log(input, format, 1, 0, stream_chunk),
                                         read_log(input, format, jobs, piece_bytes, 0));
  return d.empty() ? d : fmt::format("{} threads, pieces of {} B:\n{}", jobs, piece_bytes, d);
}

std::string first_difference(const std::string& one, const std::string& many) {
  if (one == many) return {};
  std::size_t at = 0;
  while (at < one.size() && at < many.size() && one[at] == many[at]) ++at;
  const std::size_t line_start = one.rfind('\n', at == 0 ? 0 : at - 1);
  const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
  auto line_of = [&](const std::string& s) { return s.substr(from, s.find('\n', from) - from); };
  return fmt::format("one pass: '{}'\nin pieces: '{}'", line_of(one), line_of(many));
}

}  // namespace fuzz
