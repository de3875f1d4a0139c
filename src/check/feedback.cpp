#include "servoscope/check/feedback.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "servoscope/read/formats.hpp"
#include "servoscope/read/signal_select.hpp"
#include "servoscope/serial/serial_capture.hpp"

namespace servoscope {
namespace {

// The command's pulses, as (fall, width): merged into holds once the
// capture's resolution is known.
class Pulses final : public PulseListener {
 public:
  void on_start(const std::string&, Timescale ts) override { ts_ = ts; }
  void on_pulse(const Pulse& p) override { all.push_back({p.fall, ts_.fs_per_tick * p.width(), 1}); }
  std::vector<CommandHold> all;

 private:
  Timescale ts_;
};

// The feedback's samples, in degrees, into bins of `bin` ticks, each at the
// mean time of its samples.
class Bins {
 public:
  Bins(const std::string& file, FeedbackCapture& out) : file_(file), out_(out) {}
  void set_bin(Tick bin, Timescale ts) {
    bin_ = std::max<Tick>(1, bin);
    out_.bin_s = ts.seconds(bin_);
  }
  // a sample `raw` (the channel's units; its range is kept) that is `deg`
  void add(Tick t, double raw, double deg, std::uint32_t line = 0) {
    if (!out_.samples++) out_.lowest = out_.highest = raw;
    out_.lowest = std::min(out_.lowest, raw);
    out_.highest = std::max(out_.highest, raw);
    last_deg_ = deg;
    const Tick b = index(t);
    if (n_ && b != bin_index_) flush(line);
    bin_index_ = b;
    sum_ += deg;
    t_sum_ += static_cast<double>(t - b * bin_);
    ++n_;
  }
  // A variable's value holds until it changes (a VCD writes only changes):
  // the bins since the last one filled get its value, up to `t`'s bin.
  // A gap that would pass the ceiling is refused before any bin is filled
  // (filling 16 Mi bins first took 5 s), at the capture's end too, where
  // the fill was cut short without a word.
  void hold_to(Tick t, std::uint32_t line = 0) {
    if (!n_) return;
    const Tick b = index(t);
    if (b <= bin_index_ + 1) return;
    flush(line);
    // exact in unsigned arithmetic: b > bin_index_ + 1, and both are int64
    const std::uint64_t gap = static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(bin_index_) - 1;
    if (gap > kMaxFeedbackBins - out_.bins.size()) refuse(line);
    for (Tick k = bin_index_ + 1; k < b; ++k) out_.bins.push_back({k * bin_ + bin_ / 2, last_deg_});
    bin_index_ = b - 1;
  }
  void flush(std::uint32_t line = 0) {
    if (!n_) return;
    if (out_.bins.size() >= kMaxFeedbackBins) refuse(line);
    // at the mean of its samples' times: one sample a bin stays where it was taken
    out_.bins.push_back({bin_index_ * bin_ + std::llround(t_sum_ / static_cast<double>(n_)), sum_ / static_cast<double>(n_)});
    sum_ = t_sum_ = 0;
    n_ = 0;
  }

 private:
  [[noreturn]] void refuse(std::uint32_t line) const {
    throw InputError({file_, line, 0}, fmt::format("the feedback runs past {} bins of {}: longer than a calibration "
                                                   "run needs (cut the capture to its steps)",
                                                   kMaxFeedbackBins, format_duration(out_.bin_s, 1e-6)));
  }
  // floor(t / bin_), without negating t (INT64_MIN has no negation)
  Tick index(Tick t) const { return t >= 0 ? t / bin_ : -(-(t + 1) / bin_) - 1; }
  const std::string& file_;
  FeedbackCapture& out_;
  Tick bin_ = 1, bin_index_ = 0;
  double sum_ = 0, t_sum_ = 0;  // of the bin's samples: degrees, and ticks into the bin
  std::uint64_t n_ = 0;
  double last_deg_ = 0;         // the latest sample, in degrees
};

// The feedback: every sample (an analog channel's through the tap, a real
// or integer variable's as its values), in degrees, into bins of 1 ms.
class Feedback final : public CaptureSink, public AnalogTap {
 public:
  Feedback(const std::string& file, const std::string& name, const FeedbackMap& map, FeedbackCapture& out)
      : file_(file), name_(name), map_(map), out_(out), bins_(file, out) {}

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    bins_.set_bin(h.timescale.ceil_ticks(femtos_from_seconds(1e-3)), h.timescale);
    // a real variable by its name or path (which select_value leaves to
    // the logic signals), else as --signal finds a channel
    const VarInfo* found = nullptr;
    for (const VarInfo& v : h.vars)
      if (v.is_real && (v.path == name_ || v.name == name_)) {
        if (found && found->signal != v.signal)
          throw InputError({file_, v.line, 0}, fmt::format("two real variables are named {}: give the whole path ({} or {})",
                                                           name_, found->path, v.path));
        found = &v;
      }
    if (found) {
      real_ = true;
      out_.feedback = found->path;
      return {Probe{found->signal, -1}};
    }
    SignalChoice c = select_value(h, file_, name_);
    out_.feedback = c.display;
    return {c.probe};
  }
  TapWindow analog_tap(std::size_t) override {
    analog_ = true;
    return {this, std::numeric_limits<Tick>::min(), std::numeric_limits<Tick>::max()};
  }
  void on_value(std::size_t, Tick t, Value v, std::uint32_t line) override {
    if (analog_ || !v.known) return;  // an analog channel's samples come through the tap
    const double x = real_ ? std::bit_cast<double>(v.bits) : static_cast<double>(v.bits);
    if (!std::isfinite(x)) throw InputError({file_, line, 0}, fmt::format("the feedback {} is not a number", out_.feedback));
    bins_.hold_to(t, line);
    bins_.add(t, x, degrees(x), line);
  }
  void on_start(Tick) override {}
  void on_end(Tick, Tick end) override {
    if (!analog_) bins_.hold_to(end);
    bins_.flush();
  }
  // AnalogTap
  void levels(double, double, double, double, double) override {}
  void sample(Tick t, double v) override { bins_.add(t, v, degrees(v)); }
  void crossing(Tick, int) override {}

 private:
  double degrees(double raw) const { return map_.given ? map_.deg(raw) : raw; }
  const std::string& file_;
  const std::string& name_;
  const FeedbackMap& map_;
  FeedbackCapture& out_;
  Bins bins_;
  bool analog_ = false, real_ = false;
};

// A Dynamixel bus: the goal positions one servo is sent (the commands), and
// the Present Position it reports to each READ of address 36 (its answer).
class Bus final : public SerialListener {
 public:
  Bus(const std::string& file, const dxl::PositionMap& map, FeedbackCapture& out) : map_(map), out_(out), bins_(file, out) {}
  void on_start(const SerialCapture& c) override {
    ts_ = c.timescale;
    bins_.set_bin(ts_.ceil_ticks(femtos_from_seconds(1e-3)), ts_);
  }
  void on_packet(const dxl::Packet&, int) override {}
  void on_goal(const dxl::GoalWrite& g, int) override {
    if (out_.servo_id < 0) out_.servo_id = g.id;
    if (g.id != out_.servo_id) return;
    ++out_.goal_writes;
    if (!out_.holds.empty() && g.position == last_) {
      ++out_.holds.back().pulses;
      return;
    }
    last_ = g.position;
    out_.holds.push_back({g.at, 0, 1, map_.degrees(g.position)});
  }
  void on_present(const dxl::GoalWrite& where, int) override {
    if (out_.servo_id >= 0 && where.id != out_.servo_id) return;
    bins_.add(where.at, where.position, map_.degrees(where.position));  // (raw: units)
  }
  void finish() { bins_.flush(); }

 private:
  const dxl::PositionMap& map_;
  FeedbackCapture& out_;
  Bins bins_;
  Timescale ts_;
  int last_ = -1;  // the goal of the hold in force, in units
};

}  // namespace

FeedbackCapture read_feedback(const std::string& file, const AnalysisOptions& options, const std::string& feedback,
                              const FeedbackMap& map) {
  if (options.source || options.live || file == "-")
    throw InputError({capture_name(file), 0, 0}, "calibrate reads the capture twice (the feedback, then the command): "
                                                 "give it a file, not a stream");
  FeedbackCapture out;
  // the feedback first: a capture without it is refused at its header,
  // before the command is measured
  const std::string name = capture_name(file);
  {
    Feedback f(name, feedback, map, out);
    Warnings ignored;  // the command's pass says what the file's oddities are
    read_capture(file, options.format, f, ignored, options.analog);
  }
  if (out.samples == 0) throw InputError({name, 0, 0}, fmt::format("the feedback {} holds no value", out.feedback));
  Pulses pulses;
  AnalysisOptions o = options;
  o.listener = &pulses;
  out.result = analyse(file, o);
  // one command while the width holds within the capture's resolution (two
  // of its steps: a sampled edge moves by one), or 2 µs
  const Femtos tol = std::max<Femtos>(2'000'000'000, 2 * out.result.resolution);
  // (each hold's width the mean of its pulses': a sampled capture's edges
  // each fall within a sample, and the mean of many is finer)
  __int128 sum = 0;
  for (const CommandHold& p : pulses.all) {
    if (!out.holds.empty() && std::llabs(p.width - out.holds.back().width) <= tol) {
      CommandHold& h = out.holds.back();
      sum += p.width;
      ++h.pulses;
      h.width = static_cast<Femtos>(sum / static_cast<__int128>(h.pulses));
    } else {
      out.holds.push_back(p);
      sum = p.width;
    }
  }
  return out;
}

FeedbackCapture read_bus_feedback(const std::string& file, const SerialOptions& options, const dxl::PositionMap& map) {
  if (options.source || file == "-")
    throw InputError({capture_name(file), 0, 0}, "calibrate reads the capture as a file: give it one, not a stream");
  FeedbackCapture out;
  out.goals = true;
  Bus bus(capture_name(file), map, out);
  const SerialCapture cap = read_serial(file, options, bus);
  bus.finish();
  out.result.file = cap.file;
  out.result.format = cap.format;
  out.result.signal = cap.signal;
  out.result.timescale = cap.timescale;
  out.result.warnings = cap.warnings;
  out.feedback = fmt::format("Present Position (36) of ID {}", out.servo_id);
  if (out.holds.empty())
    throw InputError({cap.file, 0, 0}, "the bus carries no goal position written: nothing commanded the servo");
  if (out.samples == 0)
    throw InputError({cap.file, 0, 0}, fmt::format("the bus carries no status answering a READ of Present Position (36) "
                                                   "from ID {}: the servo never said where it was",
                                                   out.servo_id));
  return out;
}

}  // namespace servoscope
