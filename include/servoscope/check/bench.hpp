// A bench file: which signal of a capture is which servo, each checked
// against its own spec in one pass over the capture (`check --bench`). It is
// the --signal NAME=SPEC list written down once, for a robot with more
// servos than a command line holds comfortably:
//
//   # hexapod.toml — the spec paths are relative to this file
//   [signals]
//   "Channel 0" = "specs/steering.toml"
//   "coxa 1"    = "specs/mg996r.toml"
//
// The signals are checked and reported in the order the file lists them.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <string>
#include <vector>

#include "servoscope/base/diagnostic.hpp"

namespace servoscope {

struct BenchSignal {
  std::string signal;  // as --signal takes it
  std::string spec;    // its spec's path, resolved against the bench file's folder
  Location where;      // the line that names it
};

// Throws InputError at the offending line and column: an unknown key, a
// value that is not a path, an empty [signals].
std::vector<BenchSignal> load_bench(const std::string& path);
std::vector<BenchSignal> parse_bench(const std::string& text, const std::string& path);

}  // namespace servoscope
