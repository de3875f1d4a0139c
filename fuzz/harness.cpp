#include "harness.hpp"

#include "servoscope/base/change_budget.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fuzz {
namespace {

// The pin models' shared ceiling, an eighth of the free budget (128 Ki
// changes): a month of servo frames is seconds of honest work, which
// libFuzzer's 2 s time-out would report as a hang (base/change_budget.hpp).
// 1 Mi was enough until the corridor spec's [servo] table put the horn model
// and its rules on every pulse: a 576-byte trace jumping 3.7e16 cycles ahead
// then took 4 s under the sanitizers (tests/regress/timer_trace-jump-horn.txt);
// at 256 Ki such traces took 0.6–1.0 s alone, past 2 s beside a build.
// The RP2040's PWM model the same (a 643-byte trace jumping 20 000 s ahead
// drew 2 M changes, 5.5 s alone: tests/regress/timer_trace-rp2040-jump.txt).
const bool kPinLimited = (servoscope::ChangeBudget::limit(servoscope::ChangeBudget::kFree / 8), true);

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// Never destroyed: the exit handler that removes it runs after the static
// destructors of everything made after it.
const std::string& private_dir() {
  static const std::string* dir = [] {
    // memory-backed when the machine has it: a file is written per input
    const char* base = std::getenv("TMPDIR");
    if (!base && ::access("/dev/shm", W_OK) == 0) base = "/dev/shm";
    auto* d = new std::string(std::string(base && *base ? base : "/tmp") + "/servoscope-fuzz-XXXXXX");
    if (!::mkdtemp(d->data())) throw std::runtime_error("fuzz harness: cannot make a scratch directory");
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(*dir, ec);
    });
    return d;
  }();
  return *dir;
}

}  // namespace

Chunks::Chunks(std::string_view input) : state_(fnv1a(input)) { whole_ = draw() % 4 == 0; }

std::uint64_t Chunks::draw() { return splitmix(state_); }

std::size_t Chunks::operator()() {
  if (whole_) return SIZE_MAX;
  // mostly tiny chunks (a boundary inside every token), sometimes larger ones
  const std::uint64_t r = draw();
  return r % 8 == 0 ? 1 + (r >> 8) % 4096 : 1 + (r >> 8) % 16;
}

std::string scratch_file(std::string_view name, std::string_view input) {
  std::string path = private_dir() + "/" + std::string(name);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("fuzz harness: cannot write " + path);
  if (!input.empty() && std::fwrite(input.data(), 1, input.size(), f) != input.size()) {
    std::fclose(f);
    throw std::runtime_error("fuzz harness: cannot write " + path);
  }
  std::fclose(f);
  return path;
}

std::string source_path(std::string_view relative) { return std::string(SERVOSCOPE_SOURCE_DIR "/") + std::string(relative); }

}  // namespace fuzz
