// Reading in pieces on several threads gives exactly what one pass gives:
// every value, line, doubt, warning and error (fuzz/pieces_check.cpp logs
// both). The truth is the one-pass reader, which the rest of the suite holds
// to the instruments' and the generator's figures; here the inputs are the
// fuzz corpora (hostile), the real captures, and generated captures edited
// to make the pieces' assumptions fail.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "pieces_check.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/generate/pulse_train.hpp"
#include "servoscope/generate/schedule.hpp"
#include "servoscope/generate/waveform.hpp"
#include "servoscope/read/formats.hpp"
#include "support.hpp"

namespace servoscope {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A few cuttings per input: thread counts and piece sizes drawn per file.
// (The one-pass read is made once, in chunks of a random size.)
void expect_same(const std::string& name, const std::string& bytes, std::string_view format, std::mt19937_64& rng,
                 std::size_t max_piece, int rounds = 3) {
  const std::string one = fuzz::read_log(bytes, format, 1, 0, 1 + rng() % 8192);
  for (int r = 0; r < rounds; ++r) {
    const unsigned jobs = 2 + static_cast<unsigned>(rng() % 3);
    const std::size_t piece = 1 + rng() % max_piece;
    const std::string m = fuzz::first_difference(one, fuzz::read_log(bytes, format, jobs, piece, 0));
    EXPECT_EQ(m, "") << name << ": " << jobs << " threads, pieces of " << piece << " B";
    if (!m.empty()) return;
  }
}

// The vcd and csv fuzz corpora, their seeds and the regression inputs:
// damaged files whose errors must come out at the same line. (Every corpus
// input is also read in pieces by its fuzz harness, Fuzz.replay.vcd and
// .csv, at one cut each; here a third of them at two more.)
TEST(Pieces, SameAsOnePassOnTheFuzzCorporaAndRegressions) {
  std::mt19937_64 rng(17);
  std::size_t n = 0;
  for (std::string_view t : {"vcd", "csv"}) {
    std::vector<std::string> files;
    const std::vector<std::string> corpus = files_in(fs::path(SERVOSCOPE_FUZZ_CORPUS) / t);
    for (std::size_t i = 0; i < corpus.size(); i += 3) files.push_back(corpus[i]);
    for (auto& f : files_in(test::source_path("fuzz/seeds/" + std::string(t)))) files.push_back(f);
    for (auto& f : files_in(test::source_path("tests/regress")))
      if (fs::path(f).filename().string().starts_with(std::string(t) + "-")) files.push_back(f);
    for (const std::string& f : files) {
      expect_same(f, test::read_file(f), t == "vcd" ? "vcd" : "", rng, 300, 2);
      ++n;
    }
  }
  EXPECT_GT(n, 500u) << "the corpora were not found";
}

// Real instruments' files (../shared/real-captures), cut small and large.
TEST(Pieces, SameAsOnePassOnRealCaptures) {
  const std::string dir = test::real_captures();
  if (dir.empty()) GTEST_SKIP() << "../shared/real-captures is absent";
  std::mt19937_64 rng(5);
  std::size_t n = 0;
  for (const std::string& f : files_in(dir)) {
    const std::string ext = fs::path(f).extension().string();
    if (ext != ".vcd" && ext != ".csv") continue;
    std::string bytes = test::read_file(f);
    // a big file's first 4 MiB, to its last whole line: its own data, in
    // a time the sanitizer build can afford
    if (bytes.size() > (4u << 20)) bytes.resize(bytes.rfind('\n', 4u << 20) + 1);
    try {
      detect_format(f, std::string_view(bytes).substr(0, 64u << 10));
    } catch (const InputError&) {
      continue;  // not a capture (a reference table)
    }
    // some 64 pieces a file, and a few hundred
    expect_same(f, bytes, "", rng, std::max<std::size_t>(4096, bytes.size() / 32), 1);
    expect_same(f, bytes, "", rng, std::max<std::size_t>(512, bytes.size() / 256), 1);
    ++n;
  }
  EXPECT_GT(n, 0u);
}

const Spec& corridor() {
  static const Spec s = load_spec(test::source_path("specs/corridor-robot.toml"));
  return s;
}

std::string generated(const std::string& format, const std::string& schedule, WaveOptions o = {}) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  make_wave_writer(format)->write(f, plan_pulses(parse_schedule(schedule, "s"), corridor()), o);
  std::fclose(f);
  std::string out(buf, len);
  std::free(buf);
  return out;
}

// Inserts `text` at the start of a random line after the header.
void insert_line(std::string& s, const std::string& text, std::mt19937_64& rng, std::size_t after) {
  std::size_t at = after + rng() % (s.size() - after);
  at = s.find('\n', at);
  if (at == std::string::npos) return;
  s.insert(at + 1, text);
}

// A VCD of the generator (its schedule is the truth the rest of the suite
// reads back), then with what a piece cannot assume: a $comment or a
// $dumpall section holding `#` lines, a value line split from its id, time
// going backwards, an unknown id, a last line without its newline.
TEST(Pieces, SameAsOnePassOnEditedGeneratedVcds) {
  WaveOptions o;
  o.state_signal = "state";
  const std::string clean = generated("vcd", "0.3s state=1; 0.2s state=5; 0.2s angle=10; 60ms off; 0.3s state=9", o);
  const std::size_t body = clean.find("$enddefinitions");
  ASSERT_NE(body, std::string::npos);
  std::mt19937_64 rng(3);
  expect_same("clean", clean, "vcd", rng, 2000, 6);

  const std::vector<std::string> edits = {"$comment\n#12\n1!\n$end\n", "$dumpall\n#99\n$end\n", "b0101\n#5\n",
                                          "#1\n",  // backwards
                                          "1~~\n", "$dumpoff\n", "x!\n#3 1!\n", "$comment #4 $end\n"};
  for (std::size_t k = 0; k < edits.size(); ++k)
    for (int r = 0; r < 4; ++r) {
      std::string s = clean;
      insert_line(s, edits[k], rng, body + 16);
      expect_same("edit " + std::to_string(k), s, "vcd", rng, 1 + rng() % 3000, 3);
    }
  std::string cut = clean.substr(0, clean.size() - 3);  // the last line without its newline
  expect_same("cut", cut, "vcd", rng, 1000, 6);
}

// Scope CSVs: the fast path's rows (time,value), and rows it declines —
// blank lines, comments, a time going backwards, a value that is not a
// number, a repeated stamp — each landing in some piece.
TEST(Pieces, SameAsOnePassOnEditedScopeCsvs) {
  std::mt19937_64 rng(11);
  WaveOptions o;
  o.noise = 0.05;
  o.rise_time = 2e-6;
  for (const char* format : {"generic", "tek-mdo", "picoscope", "keysight", "rigol"}) {
    const std::string clean = generated(format, "0.1s angle=0; 0.1s angle=120", o);
    expect_same(format, clean, "", rng, 20000, 4);
    for (const std::string edit : {"\n", "# note\n", "0.00001,1.5\n", "abc,1\n", "0.05,\n", "0.0512345,NaN\n"}) {
      std::string s = clean;
      insert_line(s, edit, rng, s.size() / 4);
      expect_same(std::string(format) + " edit", s, "", rng, 1 + rng() % 20000, 3);
    }
  }
}

// The pieces are really parsed by the workers on a clean file, and a file
// the assumptions fail on is read again in one pass, for the same result.
TEST(Pieces, WorkersParseCleanFilesAndFailuresAreReadAgain) {
  const std::string vcd = generated("vcd", "20s angle=90; 10s angle=30");
  auto stats_of = [](const std::string& bytes, std::string_view format, std::size_t piece) {
    PieceStats stats;
    MemoryAccess in(bytes);
    struct Quiet final : CaptureSink {
      std::vector<Probe> on_header(const CaptureHeader&) override { return {{0, -1}}; }
      void on_value(std::size_t, Tick, Value, std::uint32_t) override {}
      void on_start(Tick) override {}
      void on_end(Tick, Tick) override {}
    } sink;
    Warnings w;
    auto reader = make_reader(format.empty() ? detect_format("in", bytes) : std::string(format), "in", sink, w);
    read_in_pieces(in, 0, *reader, {2, 0, piece, &stats});
    return stats;
  };
  const PieceStats clean = stats_of(vcd, "vcd", 4096);
  EXPECT_GT(clean.pieces, vcd.size() / 4096 / 2);
  EXPECT_GT(clean.worker_bytes, vcd.size() * 9 / 10);  // the header and first lines go in one pass
  // a $comment of `#` lines in the middle: the pieces starting inside it
  // assumed no comment, and are read again
  std::string commented = vcd;
  std::string comment = "$comment\n";
  for (int i = 0; i < 2000; ++i) comment += "#" + std::to_string(i) + "\n";
  comment += "$end\n";
  commented.insert(commented.find('\n', commented.size() / 2) + 1, comment);
  const PieceStats c = stats_of(commented, "vcd", 4096);
  EXPECT_GT(c.one_pass_bytes, comment.size() / 2);
  EXPECT_EQ(fuzz::pieces_mismatch(commented, "vcd", 2, 4096), "");
  // a stretch with no time stamp longer than four pieces: the pieces stop
  // there (they would hold it all) and the rest is read in one pass
  std::string stampless = vcd;
  std::string run;
  for (int i = 0; i < 3000; ++i) run += i % 2 ? "0!\n" : "1!\n";
  const std::size_t stamp = stampless.find("\n#", stampless.size() / 3) + 1;
  stampless.insert(stampless.find('\n', stamp) + 1, run);  // all at that time stamp
  const PieceStats s = stats_of(stampless, "vcd", 1024);
  EXPECT_GT(s.one_pass_bytes, stampless.size() / 2);
  EXPECT_EQ(fuzz::pieces_mismatch(stampless, "vcd", 2, 1024), "");

  // a scope CSV longer than the levels' first window (2^18 samples), so
  // that the edge pass skips settled blocks of the pieces in one step
  WaveOptions o;
  o.sample_interval = 1'000'000'000;  // 1 µs
  o.noise = 0.02;
  o.rise_time = 3e-6;
  o.overshoot = 0.05;
  const std::string csv = generated("generic", "0.2s angle=45; 0.2s angle=150; 0.1s angle=90", o);
  const PieceStats k = stats_of(csv, "", 1 << 16);
  EXPECT_GT(k.worker_bytes, csv.size() * 9 / 10);
  EXPECT_EQ(fuzz::pieces_mismatch(csv, "", 2, 1 << 16), "");
  EXPECT_EQ(fuzz::pieces_mismatch(csv, "", 3, 777), "");
}

// A time column printed with six significant digits ({:.6g}, as a script's
// default print does): from 1 s on it steps 10 µs while the samples are 1 µs
// apart, so 9 rows in 10 repeat the stamp before them. The truth is the
// printed text itself: the test counts the rows whose stamp is the string
// before it. The count must come out whole in one pass — whose hot path had
// counted none, so that a file whose first rows were fine got no doubt —
// and in pieces, where the settled blocks the edge pass skips in one step
// have to carry their rows' repeats (more than 2^18 samples, so that blocks
// are skipped).
TEST(Pieces, CoarseTimeIsCountedRowByRowInOnePassAndInPieces) {
  std::string csv = "time,ch1\n";
  std::string last;
  std::uint64_t rows = 0, repeats = 0, first_repeat = 0;
  for (long i = 0; i < 300000; ++i) {
    const double t = 0.95 + static_cast<double>(i) * 1e-6;
    const bool high = std::fmod(t, 0.020) < 0.0015;
    const std::string stamp = fmt::format("{:.6g}", t);
    ++rows;
    if (stamp == last && repeats++ == 0) first_repeat = rows + 1;  // (the header is line 1)
    last = stamp;
    csv += fmt::format("{},{:.3f}\n", stamp, (high ? 5.0 : 0.0) + 0.01 * static_cast<double>(i % 7) / 7);
  }
  ASSERT_GT(repeats, 200000u);
  ASSERT_GT(first_repeat, 50000u);  // the first 50 000 rows are fine: the doubt must come from the hot path
  const std::string one = fuzz::read_log(csv, "", 1, 0, 65536);
  const std::string doubt = fmt::format("doubt time {} {} of {} rows repeat the time stamp before them", first_repeat,
                                        repeats, rows);
  EXPECT_NE(one.find(doubt), std::string::npos) << one.substr(one.find("doubt"), 300);
  EXPECT_EQ(fuzz::pieces_mismatch(csv, "", 2, 1 << 16), "");
  EXPECT_EQ(fuzz::pieces_mismatch(csv, "", 3, 777), "");
  EXPECT_EQ(fuzz::pieces_mismatch(csv, "", 2, 31), "");
}

// The command line: a file of the threshold's size cut into pieces by
// pread, the same report as one thread (SERVOSCOPE_PIECES lowers the size
// at which a file is cut, and the pieces').
TEST(Pieces, CommandLineGivesTheSameReportOnAnyNumberOfThreads) {
  WaveOptions o;
  o.state_signal = "state";
  const std::string vcd = test::write_file("pieces.vcd", generated("vcd", "10s state=1; 10s state=7; 5s state=11", o));
  o = {};
  o.sample_interval = 2'000'000'000;
  const std::string csv = test::write_file("pieces.csv", generated("generic", "0.2s angle=45; 0.1s angle=170", o));
  for (const std::string& f : {vcd, csv}) {
    const std::string args = "check " + f + " --spec specs/corridor-robot.toml --json - ";
    const auto one = test::run_servoscope(args + "-j 1");
    ASSERT_FALSE(one.out.empty());
    // (pieces of 7 bytes: a piece per line or two of the VCD)
    for (const char* cut : {"0,1000", "0,65536", f == vcd ? "0,7" : "0,4096"}) {
      const auto two = test::run_servoscope(args + "-j 2", SERVOSCOPE_SOURCE_DIR, "/dev/null",
                                            std::string("SERVOSCOPE_PIECES=") + cut);
      EXPECT_EQ(two.status, one.status) << f << " " << cut;
      EXPECT_EQ(two.out, one.out) << f << " " << cut;
    }
  }
}

}  // namespace
}  // namespace servoscope
