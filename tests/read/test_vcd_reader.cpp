// The VCD reader against every dialect it meets, fed in chunks of every size.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "servoscope/check/analysis.hpp"
#include "servoscope/read/formats.hpp"
#include "servoscope/read/signal_select.hpp"
#include "servoscope/read/vcd_reader.hpp"
#include "support.hpp"

namespace test = servoscope::test;

using namespace servoscope;

namespace {

// Records the header and every delivered change as text, for comparison.
class Recorder final : public CaptureSink {
 public:
  std::vector<std::string> select;  // queries; empty: all 1-bit signals
  CaptureHeader header;
  std::string events;
  Tick start = -1, end = -1;

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    header = h;
    std::vector<Probe> p;
    for (auto& q : select) p.push_back(select_value(h, "t.vcd", q).probe);
    return p;
  }
  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    events += v.known ? fmt::format("{}@{}={}:{}\n", probe, t, v.bits, line) : fmt::format("{}@{}=x:{}\n", probe, t, line);
  }
  void on_start(Tick s) override { events += fmt::format("start {}\n", s); }
  void on_end(Tick s, Tick e) override {
    start = s;
    end = e;
    events += fmt::format("end {} {}\n", s, e);
  }
};

std::string feed(const std::string& text, std::size_t chunk, std::vector<std::string> select) {
  Recorder r;
  r.select = std::move(select);
  Warnings w;
  auto reader = make_vcd_reader("t.vcd", r, w);
  for (std::size_t i = 0; i < text.size() && !reader->done(); i += chunk)
    reader->feed(std::string_view(text).substr(i, chunk));
  if (!reader->done()) reader->finish();
  return r.events;
}

std::string error_of(const std::string& text, std::vector<std::string> select = {}) {
  try {
    feed(text, text.size() + 1, std::move(select));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// simavr 1.6: no #0, initial x, 8-bit vectors without range, no final stamp.
const std::string kSimavr =
    "$timescale 10ns $end\n$scope module logic $end\n$var wire 1 ! OC1A $end\n$var wire 8 \" PORTD $end\n"
    "$upscope $end\n$enddefinitions $end\n$dumpvars\nx!\nbxxxxxxxx \"\n$end\n#1275\n0!\n#1287\nb00000000 \"\n"
    "#1293\nb00000011 \"\n#1431\n1!\n#151437\n0!\n";

// libsigrok: $date/$version/$comment, changes on the time stamp line.
const std::string kSigrok =
    "$date Mon Dec 14 18:23:18 2026 $end\n$version libsigrok 0.5.2 $end\n$comment\n  Acquisition with 2/2 channels\n"
    "$end\n$timescale 100 ps $end\n$scope module libsigrok $end\n$var wire 1 ! 0 $end\n$var wire 1 \" 4 $end\n"
    "$upscope $end\n$enddefinitions $end\n#0 1! 0\"\n#55833 1\"\n#135833 0\" 0!\n#215833 1\" 1!\n#295833\n";

// Icarus Verilog: nested scopes, shared ids, ranges, multi-char ids, $comment in the body.
const std::string kIcarus =
    "$date\n\tSat Oct 26 2019\n$end\n$version\n\tIcarus Verilog\n$end\n$timescale\n\t1ps\n$end\n"
    "$scope module tb $end\n$var reg 1 # clk $end\n$var wire 8 ab data [7:0] $end\n"
    "$scope module dut $end\n$var wire 1 # clk $end\n$var reg 4 %% nib[3:0] $end\n$upscope $end\n$upscope $end\n"
    "$enddefinitions $end\n#0\n$dumpvars\n0#\nb0 ab\nbx %%\n$end\n$comment a note\nover lines $end\n"
    "#10\n1#\nb10100101 ab\n#20\n0#\nb1 %%\n#30\n1#\n";

}  // namespace

TEST(VcdReader, ReadsSimavrDialect) {
  EXPECT_EQ(feed(kSimavr, 1 << 20, {"OC1A", "PORTD", "PORTD[1]"}),
            "start 0\n0@0=x:8\n1@0=x:9\n2@0=x:9\n0@1275=0:12\n1@1287=0:14\n2@1287=0:14\n1@1293=3:16\n2@1293=1:16\n"
            "0@1431=1:18\n0@151437=0:20\nend 0 151437\n");
}

TEST(VcdReader, ReadsSigrokDialect) {
  EXPECT_EQ(feed(kSigrok, 1 << 20, {"4"}),
            "start 0\n0@0=0:12\n0@55833=1:13\n0@135833=0:14\n0@215833=1:15\nend 0 295833\n");
}

TEST(VcdReader, ReadsIcarusDialect) {
  Recorder r;
  r.select = {"tb.dut.clk", "data[7]", "data", "nib"};
  Warnings w;
  auto reader = make_vcd_reader("t.vcd", r, w);
  reader->feed(kIcarus);
  reader->finish();
  ASSERT_EQ(r.header.vars.size(), 4u);
  EXPECT_EQ(r.header.signal_count, 3u);  // clk declared twice with one id
  EXPECT_EQ(r.header.vars[2].path, "tb.dut.clk");
  EXPECT_EQ(r.header.vars[1].msb, 7);
  EXPECT_EQ(r.header.vars[3].name, "nib");
  EXPECT_EQ(r.header.timescale.fs_per_tick, 1000);
  EXPECT_EQ(r.events,
            "start 0\n0@0=0:21\n1@0=0:22\n2@0=0:22\n3@0=x:23\n0@10=1:28\n1@10=1:29\n2@10=165:29\n0@20=0:31\n3@20=1:32\n"
            "0@30=1:34\nend 0 30\n");
}

TEST(VcdReader, EveryChunkSizeGivesTheSameEvents) {
  for (const std::string* text : {&kSimavr, &kSigrok, &kIcarus}) {
    std::vector<std::string> sel = text == &kIcarus ? std::vector<std::string>{"clk", "data", "data[0]"}
                                   : text == &kSimavr ? std::vector<std::string>{"OC1A", "PORTD"}
                                                      : std::vector<std::string>{"0", "4"};
    const std::string whole = feed(*text, text->size(), sel);
    for (std::size_t chunk : {1, 2, 3, 7, 13, 64})
      EXPECT_EQ(feed(*text, chunk, sel), whole) << "chunk " << chunk;
  }
}

TEST(VcdReader, AcceptsCrlfDumpOffOnAllAndVariants) {
  std::string t =
      "$timescale 1 us $end\r\n$var wire 1 ! a $end\r\n$var real 64 r v $end\r\n$enddefinitions $end\r\n"
      "#0\r\n$dumpvars 0! r0.5 r $end\r\n#5 1! r1e-3 r\r\n#7 $dumpoff x! $end\r\n#9 $dumpon 1! $end\r\n"
      "#11 $dumpall 1! $end\r\n#12 Z! L! H!\r\n";
  EXPECT_EQ(feed(t, 5, {"a"}),
            "start 0\n0@0=0:6\n0@5=1:7\n0@7=x:8\n0@9=1:9\n0@11=1:10\n0@12=x:11\n0@12=0:11\n0@12=1:11\nend 0 12\n");
}

TEST(VcdReader, VectorsLeftExtendPerStandard) {
  std::string t =
      "$timescale 1ns $end\n$var wire 8 ! v $end\n$enddefinitions $end\n#0 b1 !\n#1 bx1 !\n#2 b01 !\n";
  EXPECT_EQ(feed(t, 100, {"v", "v[7]", "v[0]"}),
            "start 0\n0@0=1:4\n1@0=0:4\n2@0=1:4\n0@1=x:5\n1@1=x:5\n2@1=1:5\n0@2=1:6\n1@2=0:6\n2@2=1:6\nend 0 2\n");
}

TEST(VcdReader, StopsAfterTheHeaderWhenNoProbesAreWanted) {
  EXPECT_EQ(feed(kSimavr + "garbage that is never read\n", 4, {}), "");
}

struct BadCase {
  const char* name;
  std::string text;
  const char* error;
};

class VcdBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(VcdBadInput, IsRejectedWithItsLocation) {
  EXPECT_EQ(error_of(GetParam().text, {"a"}), GetParam().error);
}

const std::string kHead = "$timescale 1ns $end\n$var wire 1 ! a $end\n$enddefinitions $end\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, VcdBadInput,
    ::testing::Values(
        BadCase{"empty", "", "t.vcd: error: empty file: no VCD header"},
        BadCase{"no_enddefinitions", "$timescale 1ns $end\n$var wire 1 ! a $end\n",
                "t.vcd:2: error: file ends in the header: no $enddefinitions (truncated file?)"},
        BadCase{"unclosed_var", "$timescale 1ns $end\n$var wire 1 ! a\n",
                "t.vcd:2: error: file ends inside $var (no $end: truncated file?)"},
        BadCase{"unknown_id", kHead + "#0 1!\n#5 1?\n",
                "t.vcd:5:5: error: unknown identifier code '?' (no $var declares it)"},
        BadCase{"time_backwards", kHead + "#10 1!\n#5 0!\n", "t.vcd:5:1: error: time goes backwards: #5 after #10"},
        BadCase{"garbage_bytes", kHead + "#0 1!\n\x89PNG\x01\n",
                "t.vcd:5:1: error: unexpected '\\x89PNG' in the value change section"},
        BadCase{"control_byte", kHead + "#0 1!\n\x01\n",
                "t.vcd:5:1: error: unexpected control byte 0x01: not a VCD file"},
        BadCase{"truncated_vector", kHead + "#0 b101", "t.vcd:4: error: file ends in the middle of a value change (truncated file?)"},
        BadCase{"truncated_dumpvars", kHead + "$dumpvars\n0!\n",
                "t.vcd:5: error: file ends inside $dumpvars (no $end: truncated file?)"},
        BadCase{"bad_timestamp", kHead + "#12a\n", "t.vcd:4:1: error: bad time stamp '#12a'"},
        BadCase{"bad_bit", kHead + "#0 b10q1 !\n", "t.vcd:4:7: error: bad bit 'q' in vector value"},
        BadCase{"scalar_without_id", kHead + "#0 1\n", "t.vcd:4:4: error: value '1' has no identifier code"},
        BadCase{"bad_timescale", "$timescale 3 ns $end\n",
                "t.vcd:1:1: error: bad $timescale '3ns': expected 1, 10 or 100 and s, ms, us, ns, ps or fs"},
        BadCase{"text_not_vcd", "hello world\n",
                "t.vcd:1:1: error: expected a $keyword such as $var or $scope, found 'hello': not a VCD header"},
        BadCase{"upscope_without_scope", "$upscope $end\n", "t.vcd:1:1: error: $upscope without an open $scope"},
        BadCase{"var_too_short", "$var wire 1 ! $end\n",
                "t.vcd:1:1: error: $var needs a type, a size, an identifier code and a name"},
        BadCase{"stray_end", kHead + "$end\n",
                "t.vcd:4:1: error: $end without an open $dumpvars/$dumpall/$dumpon/$dumpoff"},
        BadCase{"bad_real", kHead + "#0 r1.2.3 !\n", "t.vcd:4:4: error: bad real value 'r1.2.3'"}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- real captures (../shared/real-captures; skipped when absent) ----------

namespace {

#define REQUIRE_REAL_CAPTURES()                                                        \
  if (test::real_captures().empty()) GTEST_SKIP() << "../shared/real-captures is absent"

FileResult measure_real(const std::string& rel, const std::string& signal) {
  AnalysisOptions o;
  o.signal = signal;
  return analyse(test::real_captures() + "/" + rel, o);
}

// Pulses of a file read through the reader in chunks of `chunk` bytes.
std::string pulses_in_chunks(const std::string& path, const std::string& signal, std::size_t chunk) {
  struct Collect final : CaptureSink, PulseSink {
    std::string signal, out;
    PulseDetector det{Polarity::high, *this};
    std::vector<Probe> on_header(const CaptureHeader& h) override { return {select_signal(h, "f", signal).probe}; }
    void on_value(std::size_t, Tick t, Value v, std::uint32_t line) override { det.level(t, v, line); }
    void on_start(Tick) override {}
    void on_end(Tick, Tick e) override {
      det.finish();
      out += fmt::format("end {}\n", e);
    }
    void on_pulse(const Pulse& p) override { out += fmt::format("{} {} {} {}\n", p.rise, p.fall, p.period, p.line); }
  } c;
  c.signal = signal;
  Warnings w;
  auto reader = make_vcd_reader(path, c, w);
  const std::string text = test::read_file(path);
  for (std::size_t i = 0; i < text.size(); i += chunk) reader->feed(std::string_view(text).substr(i, chunk));
  reader->finish();
  return c.out;
}

}  // namespace

TEST(RealCaptures, LidarLiteMatchesReferenceFigures) {
  REQUIRE_REAL_CAPTURES();
  FileResult r = measure_real("saleae-pwm/lidarlite_5mhz.vcd", "PWM");
  EXPECT_EQ(r.timescale.fs_per_tick, 100'000'000);  // 100 ns
  EXPECT_EQ(r.pulses(), 1802u);
  EXPECT_EQ(r.width.min(), 180);       // 18.0 µs
  EXPECT_EQ(r.width.max(), 6691080);   // 669.108 ms
  EXPECT_EQ(r.period.min(), 83992);    // 8.3992 ms
}

TEST(RealCaptures, AlsaPwmMatchesReferenceFigures) {
  REQUIRE_REAL_CAPTURES();
  FileResult r = measure_real("saleae-pwm/alsa_pwmtest.vcd", "4");
  EXPECT_EQ(r.timescale.fs_per_tick, 100'000);  // 100 ps
  EXPECT_EQ(r.pulses(), 520843u);
  EXPECT_EQ(r.width.min(), 28334);   // 2.8334 µs
  EXPECT_EQ(r.width.max(), 123750);  // 12.3750 µs
  EXPECT_NEAR(r.width.mean() * 1e-10, 8.0507e-6, 0.00005e-6);
  EXPECT_EQ(r.period.min(), 147500);  // 14.750 µs
  EXPECT_EQ(r.period.max(), 175000);  // 17.500 µs
  EXPECT_NEAR(r.period.mean() * 1e-10, 16.0018e-6, 0.00005e-6);
}

TEST(RealCaptures, ChunkSizeDoesNotChangePulses) {
  REQUIRE_REAL_CAPTURES();
  const std::string lidar = test::real_captures() + "/saleae-pwm/lidarlite_5mhz.vcd";
  const std::string whole = pulses_in_chunks(lidar, "PWM", 1 << 30);
  EXPECT_EQ(pulses_in_chunks(lidar, "PWM", 1), whole);
  EXPECT_EQ(pulses_in_chunks(lidar, "PWM", 4093), whole);
  const std::string alsa = test::real_captures() + "/saleae-pwm/alsa_pwmtest.vcd";
  EXPECT_EQ(pulses_in_chunks(alsa, "4", 1021), pulses_in_chunks(alsa, "4", 1 << 30));
}

TEST(RealCaptures, IcarusVectorsAndSigrokRealsParse) {
  REQUIRE_REAL_CAPTURES();
  FileResult r = measure_real("sigrok-vcd/vectors-integers.vcd", "tb_uwam_psf2.dut.clk_i");
  EXPECT_EQ(r.pulses(), 22u);
  EXPECT_EQ(r.period.min(), 4);  // timescale 1 s
  FileResult a = measure_real("sigrok-vcd/real-analog.vcd", "D0");
  EXPECT_EQ(a.timescale.fs_per_tick, 1'000'000'000);
  EXPECT_GT(a.pulses(), 100u);
  const std::string vi = test::real_captures() + "/sigrok-vcd/vectors-integers.vcd";
  EXPECT_EQ(pulses_in_chunks(vi, "clk_i", 1), pulses_in_chunks(vi, "clk_i", 1 << 30));
}
