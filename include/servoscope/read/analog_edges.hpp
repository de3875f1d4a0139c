// From sampled volts to logic edges, the IEEE 181 way:
//   state levels  the modes of the lower and upper halves of the amplitude
//                 histogram (or given: --levels LOW,HIGH)
//   edges         the 50 % reference (configurable) with a hysteresis band
//                 (default 10 % of the amplitude, centred on it) so noise makes
//                 no edges; the edge time is the last crossing of the
//                 reference before the band was left, linearly interpolated
//                 between the two samples around it
//   metrics       10–90 % transition time and overshoot of each edge
//   glitches      optional: two edges closer than min_width are both dropped
//   invalid       a NaN sample (the reader's mark for NaN, ±Inf and overrange
//                 values) breaks the pulse train like x in a VCD: the level
//                 becomes unknown, no width is measured across it, and it
//                 counts for no level
// Levels come from the first kLevelSamples samples, buffered, when their
// histogram has two clear modes (separability η ≥ 0.9). When it has not — a
// servo that starts late in a single-shot record, a probe not yet connected
// — every sample goes on into a histogram whose range adapts (bins merge in
// pairs as it grows: constant memory, exact counts), the last kLevelSamples
// samples are kept in a ring, and the levels are decided from everything
// seen as soon as two clear modes appear; the ring is then replayed, so the
// first pulses are measured as if the servo had started at t = 0. A record
// that never shows two clear modes gets levels from its whole histogram,
// flagged (AnalogLevels::bimodal) so that every report says so.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "servoscope/read/capture.hpp"
#include "servoscope/base/huge_pages.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope {

struct AnalogOptions {
  std::optional<std::pair<double, double>> levels;  // LOW, HIGH volts
  double mid = 0.5;          // reference, fraction of the amplitude
  double hysteresis = 0.10;  // band width, fraction of the amplitude
  Femtos min_width = 0;      // glitch filter (0 = off)
};

struct EdgeMetrics {
  bool rising = true;
  Tick transition = -1;   // 10–90 % (rising) or 90–10 % (falling) time; -1 unknown
  double overshoot = 0;   // beyond the level the edge went to, fraction of the amplitude
  // false: the 10 % and the 90 % crossing lie between the same two samples,
  // so the transition is shorter than the samples resolve; `transition` is
  // then that sample interval, a bound, not a measurement (interpolating a
  // one-sample step gives 80 % of the interval whatever the edge)
  bool resolved = true;
};

// The amplitude histogram of every sample while no two clear modes appeared
// (at namespace scope: an optional of a nested class with member initialisers
// is not constructible inside its enclosing class, for clang).
struct AmplitudeSurvey {
  static constexpr int kBins = 1000;
  double lo = 0, width = 0;  // bin k holds [lo + k·width, lo + (k+1)·width)
  std::vector<std::uint64_t> n;
  std::vector<double> sum;
  std::uint64_t total = 0;
  double vmin = 0, vmax = 0;
  void start(double lo, double hi);
  void add(double v);
  double separability() const;
  std::pair<double, double> modes() const;  // of the lower and upper half of [vmin, vmax]
};

struct WindowHistogram;

class AnalogEdges {
 public:
  static constexpr std::size_t kLevelSamples = 1u << 18;
  static constexpr std::size_t kWindowAtOnce = 1u << 14;  // samples after which the window's room is taken whole
  static constexpr std::uint64_t kSurveyCheck = 1u << 16;  // samples between two looks for two modes

  // `emit(t, level)` is called for each edge (level 0 or 1) and `metrics` for
  // its transition time and overshoot once known.
  struct Output {
    virtual ~Output() = default;
    virtual void edge(Tick t, int level, std::uint32_t line) = 0;
    virtual void metrics(const EdgeMetrics& m) = 0;
    virtual void levels(const AnalogLevels&) {}
  };

  AnalogEdges(const AnalogOptions& o, Timescale ts, Output& out, TapWindow tap = {})
      : opt_(o), tap_(tap), out_(out), min_width_(ts.ceil_ticks(o.min_width)) {}
  void sample(Tick t, double v, std::uint32_t line) {
    // Most samples sit on a settled level, beyond every reference, as did
    // the one before: nothing can cross, only the peak moves.
    if (quiet_ok_ && ((state_ == 1 && v > quiet_hi_ && prev_v_ > quiet_hi_) || (state_ == 0 && v < quiet_lo_ && prev_v_ < quiet_lo_))) {
      peak_ = state_ == 1 ? std::max(peak_, v) : std::min(peak_, v);
      prev_t_ = t;
      prev_v_ = v;
      return;
    }
    sample_any(t, v, line);
  }
  // Samples whose values all lie in [lo, hi], the last (t_last, v_last):
  // when each would take the quiet path above (all beyond the quiet bound on
  // the settled level's side, and the sample before too), their effect is
  // applied at once and true returned; else nothing is done (false) and
  // each is to be given to sample(). Only the order of a max changes, which
  // cannot change its value.
  bool skip_quiet(double lo, double hi, Tick t_last, double v_last) {
    if (!quiet_ok_) return false;
    if (state_ == 1 && lo > quiet_hi_ && prev_v_ > quiet_hi_) peak_ = std::max(peak_, hi);
    else if (state_ == 0 && hi < quiet_lo_ && prev_v_ < quiet_lo_) peak_ = std::min(peak_, lo);
    else return false;
    prev_t_ = t_last;
    prev_v_ = v_last;
    return true;
  }
  void finish();
  bool flat() const { return flat_; }  // one level only: no edges
  // The quiet bounds, once the levels are known and no tap watches: a
  // reader's worker threads use them to tell which blocks of samples the
  // edge pass will skip, and need not keep those samples. A guess only
  // for them: skip_quiet() still decides.
  bool quiet_bounds(double& lo, double& hi) const {
    if (!ready_ || flat_ || tap_.tap) return false;
    lo = quiet_lo_;
    hi = quiet_hi_;
    return true;
  }

 private:
  struct Buffered {
    Tick t;
    float v;
    std::uint32_t line;
  };
  void sample_any(Tick t, double v, std::uint32_t line);
  void decide_levels(const WindowHistogram* window = nullptr);  // the window's histogram, when made already
  void first_window_full();
  void set_references(std::uint64_t surveyed, bool late);
  void process(Tick t, double v, std::uint32_t line);
  void transition(bool have_first, Tick first, Tick from, Tick t, double v, double level);
  void invalid(Tick t, std::uint32_t line);
  void deliver(Tick t, int level, std::uint32_t line);
  static Tick cross(Tick t0, double v0, Tick t1, double v1, double ref);

  using Survey = AmplitudeSurvey;
  void survey(Tick t, double v, std::uint32_t line);
  void decide_from_survey(bool bimodal);
  void replay_ring();

  AnalogOptions opt_;
  TapWindow tap_;
  bool surveying_ = false;
  std::optional<Survey> survey_;
  std::size_t ring_next_ = 0;     // the oldest sample of the full ring
  std::uint64_t since_check_ = 0;
  double separability_ = 1;
  Output& out_;
  Tick min_width_;
  std::vector<Buffered, HugePageAllocator<Buffered>> buffer_;  // the first window (4 MB), then the ring
  bool ready_ = false, flat_ = false;
  double low_ = 0, high_ = 0, mid_ = 0, upper_ = 0, lower_ = 0, r10_ = 0, r90_ = 0;
  double quiet_hi_ = 0, quiet_lo_ = 0;  // beyond these (both samples) nothing can cross
  bool quiet_ok_ = false;               // levels known, a previous sample, no tap
  int state_ = -1;  // -1 unknown, 0 low, 1 high
  bool have_prev_ = false;
  Tick prev_t_ = 0;
  double prev_v_ = 0;
  Tick up_mid_ = 0, down_mid_ = 0, up10_ = 0, down90_ = 0;
  Tick up10_from_ = 0, down90_from_ = 0;  // the sample before each of those crossings
  bool have_up_mid_ = false, have_down_mid_ = false, have_up10_ = false, have_down90_ = false;
  bool want90_ = false, want10_ = false;
  Tick edge_t_ = 0;
  double peak_ = 0;
  EdgeMetrics pending_metrics_;
  bool have_metrics_ = false;
  // glitch filter: an edge held until the next one shows it is not a glitch
  bool held_ = false;
  Tick held_t_ = 0;
  int held_level_ = 0;
  std::uint32_t held_line_ = 0;
};

// The Output every reader gives an analog channel: its edges, transition
// metrics and levels go to `sink` as probe `probe`'s (level −1, an invalid
// sample, as an unknown value).
class ProbeOutput final : public AnalogEdges::Output {
 public:
  ProbeOutput(CaptureSink& sink, std::size_t probe) : sink_(sink), probe_(probe) {}
  void edge(Tick t, int level, std::uint32_t line) override {
    sink_.on_value(probe_, t, level < 0 ? Value{0, false} : Value{static_cast<std::uint64_t>(level), true}, line);
  }
  void metrics(const EdgeMetrics& m) override { sink_.on_edge_metrics(probe_, m); }
  void levels(const AnalogLevels& l) override { sink_.on_levels(probe_, l); }

 private:
  CaptureSink& sink_;
  std::size_t probe_;
};

}  // namespace servoscope
