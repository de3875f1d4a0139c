// Writes a servo's stream as sigrok-cli writes it to a pipe: a VCD at 1 ns of
// one 50 Hz servo (1.5 ms pulses; one of 2.5 ms at the start of every hour),
// to standard output, for HOURS of capture and as fast as the reader takes it
// — the input of scripts/bench's long watch (memory flat over a day).
//   servoscope-bench-stream HOURS
#include <cstdint>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s HOURS\n", argv[0]);
    return 2;
  }
  static char buf[1 << 20];
  std::setvbuf(stdout, buf, _IOFBF, sizeof buf);
  const std::uint64_t frames = std::strtoull(argv[1], nullptr, 10) * 3600 * 50;
  std::fputs("$timescale 1 ns $end\n$scope module libsigrok $end\n$var wire 1 ! D0 $end\n$upscope $end\n"
             "$enddefinitions $end\n#0\n0!\n",
             stdout);
  for (std::uint64_t k = 0; k < frames; ++k) {
    const std::uint64_t t = k * 20'000'000 + 1000, w = k % 180'000 == 0 ? 2'500'000 : 1'500'000;
    if (std::printf("#%llu\n1!\n#%llu\n0!\n", static_cast<unsigned long long>(t), static_cast<unsigned long long>(t + w)) < 0)
      return 0;  // the reader has gone
  }
  std::printf("#%llu\n", static_cast<unsigned long long>(frames * 20'000'000));
  return 0;
}
