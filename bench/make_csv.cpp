// Writes a benchmark scope CSV: `time,volt` in scientific notation as scopes
// print it, a 1.5 ms pulse every 20 ms sampled at 1 µs with a little noise.
//   servoscope-bench-csv OUT.csv ROWS
#include <cstdint>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT.csv ROWS\n", argv[0]);
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    std::perror(argv[1]);
    return 2;
  }
  static char buf[1 << 20];
  std::setvbuf(f, buf, _IOFBF, sizeof buf);
  const long rows = std::strtol(argv[2], nullptr, 10);
  std::fputs("time,volt\n", f);
  std::uint64_t rng = 88172645463325252ull;
  for (long i = 0; i < rows; ++i) {
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    const double t = -1e-3 + static_cast<double>(i) * 1e-6;
    const long phase = i % 20000;
    const double v = (phase >= 1000 && phase < 2500 ? 4.96 : 0.04) + static_cast<double>(rng % 100) * 0.0008 - 0.04;
    std::fprintf(f, "%.6e,%.4e\n", t, v);
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
