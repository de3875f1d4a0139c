// From level changes to pulses. A pulse is a rise followed by a fall of the
// active level; its period runs to the next rise. Levels that are unknown
// (x/z) break the train: the pulse in progress is dropped and the last
// complete one gets no period, since no edge is trustworthy across them.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_MEASURE
#include "servoscope/base/stage.hpp"
#include <cstdint>

#include "servoscope/read/capture.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope {

enum class Polarity : std::uint8_t { high, low };  // which level is the pulse

struct Pulse {
  Tick rise = 0, fall = 0;
  Tick period = -1;  // rise → next rise, or -1 when there is no next rise
  std::uint32_t line = 0;       // source line of the rise
  std::uint32_t fall_line = 0;  // source line of the fall
  Tick width() const { return fall - rise; }
};

class PulseSink {
 public:
  virtual ~PulseSink() = default;
  virtual void on_pulse(const Pulse& p) = 0;
};

class PulseDetector {
 public:
  PulseDetector(Polarity polarity, PulseSink& sink) : polarity_(polarity), sink_(sink) {}
  void level(Tick t, Value v, std::uint32_t line);
  void finish();  // emits the last pulse (without a period)

 private:
  enum class State : std::uint8_t { unknown, idle, active, active_untimed };
  void flush();

  Polarity polarity_;
  PulseSink& sink_;
  State state_ = State::unknown;
  Tick rise_ = 0;
  std::uint32_t rise_line_ = 0;
  bool pending_ = false;  // a complete pulse awaiting its next rise
  Pulse last_;
};

// Running statistics of a duration in ticks (Welford), in constant memory.
class DurationStats {
 public:
  void add(Tick d);
  std::uint64_t count() const { return n_; }
  Tick min() const { return min_; }
  Tick max() const { return max_; }
  double mean() const { return mean_; }
  double stddev() const;  // population standard deviation

 private:
  std::uint64_t n_ = 0;
  Tick min_ = 0, max_ = 0;
  double mean_ = 0, m2_ = 0;
};

}  // namespace servoscope
