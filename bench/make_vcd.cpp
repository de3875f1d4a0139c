// Writes a benchmark VCD like a busy simavr trace: 21 signals (the servo on
// OC1A, 12 other pins, 8 eight-bit registers), the servo 5 % of the changes
// — fewer in files so large that 20 ms frames would run past the 9223 s a
// capture may span: the other changes then crowd into at most 400 000 frames
// (8000 s). Deterministic: the same size gives the same file.
//   servoscope-bench-gen OUT.vcd MEGABYTES
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT.vcd MEGABYTES\n", argv[0]);
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    std::perror(argv[1]);
    return 2;
  }
  static char buf[1 << 20];
  std::setvbuf(f, buf, _IOFBF, sizeof buf);
  const std::uint64_t target = std::strtoull(argv[2], nullptr, 10) << 20;

  std::string head = "$timescale 10ns $end\n$scope module logic $end\n$var wire 1 ! OC1A $end\n";
  const char* pins = "\"#$%&'()*+,-";  // 12 pins
  const char* regs = "./012345";       // 8 registers
  for (int i = 0; i < 12; ++i) head += std::string("$var wire 1 ") + pins[i] + " PIN" + std::to_string(i) + " $end\n";
  for (int i = 0; i < 8; ++i) head += std::string("$var wire 8 ") + regs[i] + " REG" + std::to_string(i) + " $end\n";
  head += "$upscope $end\n$enddefinitions $end\n$dumpvars\n0!\n$end\n";
  std::fputs(head.c_str(), f);
  std::uint64_t written = head.size();

  std::uint64_t rng = 0x9E3779B97F4A7C15ull;
  auto next = [&] {
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
  };
  std::uint8_t pin_state[12] = {};
  std::uint64_t t = 0;
  const std::uint64_t frame = 2'000'000;  // 20 ms in 10 ns ticks
  // about 16 bytes a change: 38 other changes a frame, or as many as keep
  // the file within 400 000 frames
  const int others = static_cast<int>(std::max<std::uint64_t>(38, target / (400'000ull * 16) + 1));
  std::vector<std::uint64_t> when(static_cast<std::size_t>(others));
  char line[64];
  while (written < target) {
    // one 20 ms frame: a 1.0–2.0 ms pulse and the other changes
    const std::uint64_t start = t;
    const std::uint64_t width = 100'000 + next() % 100'000;
    for (auto& w : when) w = start + 1 + next() % (frame - 2);
    std::sort(when.begin(), when.end());
    bool rose = false, fell = false;
    std::uint64_t last = start;
    for (int i = 0; i <= others; ++i) {
      std::uint64_t other = i < others ? when[static_cast<std::size_t>(i)] : start + frame;
      if (i < others && other <= last) other = last + 1;  // times strictly rising, however many share a draw
      if (!rose && start <= other) {
        written += std::fprintf(f, "#%llu\n1!\n", static_cast<unsigned long long>(start));
        rose = true;
      }
      if (!fell && start + width <= other) {
        written += std::fprintf(f, "#%llu\n0!\n", static_cast<unsigned long long>(start + width));
        fell = true;
        if (other == start + width) ++other;  // not the servo's instant again
      }
      if (i == others) break;
      last = other;
      std::uint64_t r = next();
      int n;
      if (r % 38 < 26) {
        int p = static_cast<int>((r >> 8) % 12);
        pin_state[p] ^= 1;
        n = std::snprintf(line, sizeof line, "#%llu\n%c%c\n", static_cast<unsigned long long>(other),
                          pin_state[p] ? '1' : '0', pins[p]);
      } else {
        unsigned v = static_cast<unsigned>(r >> 16) & 0xff;
        char bits[9];
        for (int b = 0; b < 8; ++b) bits[b] = (v >> (7 - b)) & 1 ? '1' : '0';
        bits[8] = 0;
        n = std::snprintf(line, sizeof line, "#%llu\nb%s %c\n", static_cast<unsigned long long>(other), bits,
                          regs[(r >> 8) % 8]);
      }
      std::fwrite(line, 1, static_cast<std::size_t>(n), f);
      written += static_cast<std::uint64_t>(n);
    }
    t += frame;
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
