// Internal to the pipeline: sources of state changes that travel beside a
// capture — a state log (time_s,state) or a sensor log run through the
// Para-analyzer — read only as far as the capture has got, so a long log
// costs no memory.
#pragma once
#include <fmt/format.h>

#include <string>
#include <vector>

#include "servoscope/check/spec.hpp"
#include "servoscope/check/states.hpp"
#include "servoscope/para/para.hpp"
#include "servoscope/read/sensor_log.hpp"

namespace servoscope {

// A time-ordered source of state changes beside the capture (a state log or
// a sensor log), read as far as the capture has got.
class StateFeed {
 public:
  virtual ~StateFeed() = default;
  // Applies every change at or before capture tick t to the tracker.
  virtual void advance(Tick t, const Timescale& ts, StateTracker& tracker) = 0;
};

class StateLogFeed final : public StateFeed {
 public:
  explicit StateLogFeed(const std::string& path) : log_(path) {
    if (log_.columns().size() < 2) throw InputError({path, 1, 0}, "a state log needs two columns: time_s,state");
  }
  void advance(Tick t, const Timescale& ts, StateTracker& tr) override {
    while (true) {
      if (!have_) {
        if (!log_.next(f_)) return;
        time_ = log_.time_of(f_[0], 0);
        const double v = log_.number_of(f_[1], 1);
        if (v < 0 || v > 12 || v != static_cast<int>(v)) log_.fail(1, fmt::format("state {} is not 0..12", f_[1]));
        if (time_ < last_) log_.fail(0, "time goes backwards");
        last_ = time_;
        state_ = static_cast<int>(v);
        have_ = true;
      }
      const Tick at = ts.floor_ticks_of_ps(time_);
      if (at > t) return;
      tr.change(at, state_);
      have_ = false;
    }
  }

 private:
  CsvLog log_;
  std::vector<std::string_view> f_;
  bool have_ = false;
  Tick time_ = 0, last_ = 0;  // picoseconds
  int state_ = 0;
};

class SensorFeed final : public StateFeed {
 public:
  SensorFeed(const std::string& path, const Spec& spec) : log_(path, spec.evidence), spec_(spec) {}
  void advance(Tick t, const Timescale& ts, StateTracker& tr) override {
    while (true) {
      if (!have_) {
        if (!log_.next(row_)) return;
        have_ = true;
      }
      const Tick at = ts.floor_ticks_of_ps(row_.time);
      if (at > t) return;
      tr.change(at, para::state_of(row_.mu, row_.lambda, spec_.control, spec_.chain));
      have_ = false;
    }
  }

 private:
  SensorLog log_;
  const Spec& spec_;
  EvidenceRow row_;
  bool have_ = false;
};

}  // namespace servoscope
