// A capture read from memory in chunks of any size — what a pipe delivers —
// gives what the file gives: format detection sees enough of the head, and
// every reader carries its state across chunk boundaries.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "servoscope/check/analysis.hpp"
#include "support.hpp"

using namespace servoscope;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

FileResult from_memory(const std::string& name, const std::string& bytes, std::size_t chunk, const Spec* spec) {
  MemorySource source(bytes, [chunk] { return chunk; });
  AnalysisOptions o;
  o.source = &source;
  o.spec = spec;
  return analyse(name, o);
}

}  // namespace

TEST(MemorySource, HandsOutTheChunkSizesAsked) {
  std::size_t sizes[] = {3, 0, 5};
  std::size_t i = 0;
  MemorySource s("abcdefghij", [&] { return sizes[i++ % 3]; });
  EXPECT_EQ(s.next(), "abc");
  EXPECT_EQ(s.next(), "d");  // 0 is taken as 1
  EXPECT_EQ(s.next(), "efghi");
  EXPECT_EQ(s.next(), "j");
  EXPECT_EQ(s.next(), "");
}

TEST(MemorySource, OneByteChunksGiveTheFilesPulses) {
  const Spec spec = load_spec(test::source_path("specs/corridor-robot.toml"));
  for (const char* rel : {"captures/simavr/corridor.vcd", "captures/timer-trace/corridor.txt"}) {
    const std::string path = test::source_path(rel);
    AnalysisOptions o;
    o.spec = &spec;
    const FileResult file = analyse(path, o);
    ASSERT_GT(file.pulses(), 10u) << rel;
    for (std::size_t chunk : {1, 7, 4096}) {
      const FileResult mem = from_memory(path, slurp(path), chunk, &spec);
      EXPECT_EQ(mem.format, file.format) << rel << " chunk " << chunk;
      EXPECT_EQ(mem.pulses(), file.pulses()) << rel << " chunk " << chunk;
      EXPECT_EQ(mem.width.min(), file.width.min()) << rel;
      EXPECT_EQ(mem.width.max(), file.width.max()) << rel;
      EXPECT_EQ(mem.period.mean(), file.period.mean()) << rel;
      EXPECT_EQ(mem.violations.total(), file.violations.total()) << rel;
    }
  }
}

TEST(MemorySource, ScopeCsvDetectedFromOneByteChunks) {
  // the generator's schedule is the truth: three 1.5 ms pulses, 3 ms apart,
  // sampled every 100 µs by a Tektronix TDS record
  const std::string csv = slurp(test::source_path("fuzz/seeds/csv/seed-tek-tds.csv"));
  const FileResult r = from_memory("seed-tek-tds.csv", csv, 1, nullptr);
  EXPECT_EQ(r.format, "tek-tds");
  ASSERT_EQ(r.pulses(), 3u);
  EXPECT_NEAR(r.timescale.seconds_f(r.width.mean()), 1.5e-3, 100e-6);
  EXPECT_NEAR(r.timescale.seconds_f(r.period.mean()), 3e-3, 2e-6);  // interpolated edges, 1 % noise
}
