#include "servoscope/analysis.hpp"

#include <optional>

#include "servoscope/formats.hpp"
#include "servoscope/signal_select.hpp"

namespace servoscope {
namespace {

class Pipeline final : public CaptureSink, public PulseSink {
 public:
  Pipeline(const std::string& file, const AnalysisOptions& o, FileResult& r)
      : file_(file), opt_(o), r_(r), detector_(o.polarity, *this) {}

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    r_.timescale = h.timescale;
    SignalChoice c = select_signal(h, file_, opt_.signal);
    r_.signal = c.display;
    if (opt_.spec) {
      checker_.emplace(*opt_.spec, h.timescale, r_.violations);
      for (std::size_t i = 0; i < kRuleCount; ++i) r_.checked[i] = checker_->enabled(static_cast<Rule>(i));
    }
    if (opt_.listener) opt_.listener->on_start(r_.signal, h.timescale);
    return {c.probe};
  }

  void on_value(std::size_t, Tick t, Value v, std::uint32_t line) override { detector_.level(t, v, line); }

  void on_start(Tick start) override {
    if (checker_) checker_->begin(start);
  }

  void on_end(Tick start, Tick end) override {
    r_.start = start;
    r_.end = end;
    detector_.finish();
    if (checker_) checker_->end(end);
  }

  void on_pulse(const Pulse& p) override {
    r_.width.add(p.width());
    if (p.period >= 0) r_.period.add(p.period);
    if (checker_) checker_->on_pulse(p);
    if (opt_.listener) opt_.listener->on_pulse(p);
  }

 private:
  const std::string& file_;
  const AnalysisOptions& opt_;
  FileResult& r_;
  PulseDetector detector_;
  std::optional<Checker> checker_;
};

}  // namespace

FileResult analyse(const std::string& file, const AnalysisOptions& options) {
  FileResult r;
  r.file = file;
  r.violations = ViolationLog(options.max_violations);
  Pipeline p(file, options, r);
  r.format = read_capture(file, options.format, p, r.warnings);
  return r;
}

}  // namespace servoscope
