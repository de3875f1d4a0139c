// How a sensor log's distances become evidence for the Para-analyzer: the
// spec's [evidence] table (specs/README.md), read by the sensor log reader.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace servoscope {

// [evidence]: from ultrasonic distances to μ and λ (see specs/README.md).
struct EvidenceSpec {
  std::string proposition = "the front is free";
  std::vector<std::string> right, left;  // sensor column names; empty = by position
  std::int64_t min_range = 2'000, max_range = 400'000;  // thousandths of `unit`
  std::string unit = "cm";
  bool mean = false;                      // combine: false = min, true = mean
};

}  // namespace servoscope
