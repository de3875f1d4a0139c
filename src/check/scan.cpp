#include "servoscope/check/scan.hpp"

#include <fmt/format.h>

#include <cmath>

#include <memory>

#include "servoscope/read/formats.hpp"

namespace servoscope {
namespace {

class ScanSink final : public CaptureSink {
 public:
  ScanSink(const AnalysisOptions& o, ScanResult& r) : opt_(o), r_(r) {}

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    r_.timescale = h.timescale;
    std::vector<bool> seen(h.signal_count, false);
    std::vector<Probe> probes;
    for (const VarInfo& v : h.vars) {
      if (v.width != 1 || v.is_real || v.signal >= seen.size() || seen[v.signal]) continue;
      seen[v.signal] = true;
      ChannelScan c;
      c.name = v.path;
      c.type = v.type;
      r_.channels.push_back(c);
      if (probes.size() < kMaxScanned) {
        probes.push_back({v.signal, -1});
        trains_.push_back(std::make_unique<Train>(opt_.polarity, r_.channels.size() - 1, r_));
      }
    }
    return probes;
  }
  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override { trains_[probe]->detector.level(t, v, line); }
  void on_start(Tick start) override { r_.start = start; }
  void on_end(Tick start, Tick end) override {
    r_.start = start;
    r_.end = end;
    for (auto& t : trains_) t->detector.finish();
  }

 private:
  struct Train final : PulseSink {
    Train(Polarity p, std::size_t index, ScanResult& r) : detector(p, *this), index_(index), r_(r) {}
    void on_pulse(const Pulse& p) override {
      ChannelScan& c = r_.channels[index_];
      c.width.add(p.width());
      if (p.period >= 0) c.period.add(p.period);
    }
    PulseDetector detector;
    std::size_t index_;
    ScanResult& r_;
  };
  const AnalysisOptions& opt_;
  ScanResult& r_;
  std::vector<std::unique_ptr<Train>> trains_;
};

std::string ms(double seconds) { return fmt::format("{:.3g} ms", seconds * 1e3); }

}  // namespace

bool servo_like(const ChannelScan& c, Timescale ts, const Spec* spec) {
  if (c.width.count() < 3 || c.period.count() < 2) return false;
  const double wmin = ts.seconds(c.width.min()), wmax = ts.seconds(c.width.max());
  const double period = c.period.mean() * ts.tick_seconds();
  double lo = 0.5e-3, hi = 2.5e-3, plo = 10e-3, phi = 30e-3;
  if (spec) {
    lo = seconds_from_femtos(spec->pulse_min - spec->tolerance);
    hi = seconds_from_femtos(spec->pulse_max + spec->tolerance);
    if (spec->has_period) {
      plo = seconds_from_femtos(spec->period_min);
      phi = seconds_from_femtos(spec->period_max);
    }
  }
  return wmin >= lo && wmax <= hi && period >= plo && period <= phi;
}

ScanResult scan_capture(const std::string& file, const AnalysisOptions& options) {
  ScanResult r;
  r.file = capture_name(file);
  ScanSink sink(options, r);
  Warnings warnings;
  r.format = read_capture(file, options.format, sink, warnings, options.analog, options.progress, options.pieces);
  for (std::size_t i = 0; i < r.channels.size(); ++i) {
    ChannelScan& c = r.channels[i];
    if (i >= kMaxScanned) {
      c.why = "not scanned";
      continue;
    }
    c.servo = servo_like(c, r.timescale, options.spec);
    if (c.width.count() == 0) c.why = "no pulse";
    else if (c.period.count() == 0) c.why = fmt::format("{} pulse of {}", c.width.count(), ms(r.timescale.seconds(c.width.min())));
    else {
      const std::string lo = fmt::format("{:.3g}", r.timescale.seconds(c.width.min()) * 1e3),
                        hi = fmt::format("{:.3g}", r.timescale.seconds(c.width.max()) * 1e3);
      c.why = fmt::format("{} pulses of {} ms every {}", c.width.count(), lo == hi ? lo : lo + "–" + hi,
                          ms(c.period.mean() * r.timescale.tick_seconds()));
      if (!c.servo)
        c.serial_baud = serial_line_baud(r.timescale.seconds(c.width.min()), r.timescale.seconds(c.width.max()),
                                         c.width.mean() / c.period.mean());
      if (c.serial_baud > 0) c.why += fmt::format("; a {:.0f} bd serial line? try `servoscope decode`", c.serial_baud);
    }
  }
  return r;
}

double serial_line_baud(double shortest_s, double longest_s, double duty) {
  // a serial line's shortest high run is one bit: a common baud's, and far
  // shorter than its idle stretches
  if (!(duty >= 0.5)) return 0;
  for (const double baud : {1e6, 500e3, 250e3, 115200.0, 57600.0, 19200.0, 9600.0})
    if (std::fabs(shortest_s * baud - 1) < 0.05 && longest_s > 8 * shortest_s) return baud;
  return 0;
}

}  // namespace servoscope
