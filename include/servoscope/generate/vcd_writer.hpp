// Writing a capture's signals as a VCD (IEEE 1364 §18): the coarsest legal
// timescale (1, 10 or 100 × a unit) that holds the capture's tick exactly,
// one-character ids, a #0 with every initial value, then the changes.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_GENERATE
#include "servoscope/base/stage.hpp"
#include <cstdio>
#include <string>
#include <vector>

#include "servoscope/read/capture.hpp"

namespace servoscope {

// The timescale a VCD can declare for ticks of `fs` femtoseconds, and the
// factor from capture ticks to VCD ticks.
std::pair<Timescale, std::int64_t> vcd_timescale_for(Femtos fs);

class VcdWriter {
 public:
  struct Signal {
    std::string name;
    std::uint32_t width = 1;
    bool real = false;  // a `real` variable (IEEE 1364 §18.2.1): GTKWave draws it as an analog trace
    std::string scope = {};  // a scope of its own inside the top one ("robot"), "" = the top one
    // every change() written, an unchanged value too: a register traced at
    // each write (simavr's UDR0, where FF FF is two bytes)
    bool every_write = false;
  };
  VcdWriter(std::FILE* out, Timescale capture, std::vector<Signal> signals, const std::string& comment);
  void change(Tick t, std::size_t signal, Value v);
  void change_real(Tick t, std::size_t signal, double v);
  void finish(Tick end);  // a final time stamp, so readers know where the capture ends

 private:
  void stamp(Tick t);
  std::FILE* out_;
  std::int64_t factor_;
  std::vector<Signal> signals_;
  std::vector<Value> last_;
  std::vector<bool> seen_;
  Tick now_ = -1;
};

}  // namespace servoscope
