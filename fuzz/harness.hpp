// What every fuzz harness shares. A harness drives the library the way the
// CLI does and treats the documented input error (InputError, which the CLI
// turns into `file:line:col: error: …` and exit 2) as a correct answer;
// anything else — a sanitizer report, another exception, a hang, memory
// growth — reaches libFuzzer as a finding.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "servoscope/base/diagnostic.hpp"

namespace fuzz {

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Chunk sizes for a MemorySource, drawn from a generator seeded by the input
// itself: the same input always meets the same chunk boundaries (a finding
// replays), and different inputs meet different ones. One input in four is
// fed whole, as a file smaller than the reader's 1 MiB chunk is.
class Chunks {
 public:
  explicit Chunks(std::string_view input);
  bool whole() const { return whole_; }
  std::size_t operator()();
  std::uint64_t draw();  // also for the harness's other choices

 private:
  std::uint64_t state_;
  bool whole_;
};

// Writes `input` to a file of this process's private directory (made on
// first use, removed at exit) and returns its path: for the APIs the CLI
// calls with a path (a spec, a log).
std::string scratch_file(std::string_view name, std::string_view input);

// A file of the source tree (a bundled spec), for the harness's fixed inputs.
std::string source_path(std::string_view relative);

template <class F>
void accept_input_errors(F&& f) {
  try {
    f();
  } catch (const servoscope::InputError&) {
    // documented: the CLI reports it located and exits 2
  }
}

}  // namespace fuzz
