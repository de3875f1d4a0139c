// sigrok sessions (.sr) written here with libzip in the layout libsigrok's
// srzip output writes (checked against sessions sigrok-cli wrote: see
// tests/cli/test_channels.cpp), each channel with widths of its own, so a
// wrong bit, a lost sample at a chunk boundary or a shifted time shows.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "servoscope/check/analysis.hpp"
#include "servoscope/check/serial_check.hpp"
#include "servoscope/generate/dynamixel_line.hpp"
#include "support.hpp"

using namespace servoscope;

namespace {

// A session of `entries` (name → bytes), written as a zip file.
std::string session(const std::string& name, const std::map<std::string, std::string>& entries) {
  const std::string path = (test::temp_dir() / name).string();
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  EXPECT_NE(z, nullptr);
  for (auto& [n, bytes] : entries) {
    zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    EXPECT_GE(zip_file_add(z, n.c_str(), s, ZIP_FL_OVERWRITE), 0);
  }
  EXPECT_EQ(zip_close(z), 0);  // reads the buffers: `entries` outlives it
  return path;
}

// Logic samples at 1 MHz: bit b high for 1000 + 100·b samples at the start
// of every 20000-sample frame, five frames; unitsize bytes a sample.
std::string logic_samples(unsigned unitsize, unsigned bits) {
  std::string s;
  for (int i = 0; i < 100000; ++i) {
    const int t = i % 20000;
    std::uint32_t v = 0;
    for (unsigned b = 0; b < bits; ++b)
      if (t >= 100 && t < 100 + 1000 + 100 * static_cast<int>(b)) v |= 1u << b;
    for (unsigned k = 0; k < unitsize; ++k) s += static_cast<char>((v >> (8 * k)) & 0xff);
  }
  return s;
}

// `bytes` cut into chunk files NAME-1, NAME-2… of `size` bytes
void chunked(std::map<std::string, std::string>& e, const std::string& name, const std::string& bytes, std::size_t size) {
  for (std::size_t at = 0, k = 1; at < bytes.size(); at += size, ++k) e[name + "-" + std::to_string(k)] = bytes.substr(at, size);
}

FileResult measure(const std::string& file, const std::string& signal) {
  AnalysisOptions o;
  o.signal = signal;
  return analyse(file, o);
}

std::string error_of(const std::string& file, const std::string& signal = "") {
  try {
    measure(file, signal);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const char* kMeta8 =
    "[global]\nsigrok version=0.5.2\n\n[device 1]\ncapturefile=logic-1\ntotal probes=8\nsamplerate=1 MHz\n"
    "total analog=0\nprobe3=C\nprobe5=E\nprobe8=H\nunitsize=1\n";

}  // namespace

// The enabled probes need not start at the first (libsigrok 0.5.2's VCD
// output gets this wrong): probeN is bit N−1 of each sample, whichever are
// enabled, and the chunk files are one stream.
TEST(SigrokSession, EachProbeIsItsOwnBitWhicheverAreEnabled) {
  std::map<std::string, std::string> e{{"version", "2"}, {"metadata", kMeta8}};
  chunked(e, "logic-1", logic_samples(1, 8), 33333);
  const std::string f = session("probes.sr", e);
  for (auto [name, bit] : {std::pair{"C", 2}, {"E", 4}, {"H", 7}}) {
    const FileResult r = measure(f, name);
    EXPECT_EQ(r.format, "sigrok-session");
    EXPECT_EQ(r.pulses(), 5u) << name;  // each frame's rise at its sample 100
    EXPECT_EQ(r.width.min(), r.width.max());
    EXPECT_EQ(r.width.min() * r.timescale.fs_per_tick, (1000 + 100LL * bit) * 1'000'000'000) << name;
  }
  EXPECT_EQ(measure(f, "4").signal, "E");  // the instrument's number: probe5 is channel 4, as D4 is
  // three servo signals: none chosen for the user, each said
  EXPECT_NE(error_of(f).find("3 channels, 3 of them like a servo signal"), std::string::npos) << error_of(f);
}

// Two bytes a sample, chunk files of an odd size: samples cut across files.
TEST(SigrokSession, SamplesCutAcrossChunkFilesStayWhole) {
  std::map<std::string, std::string> e{
      {"version", "2"},
      {"metadata", "[device 1]\ncapturefile=logic-1\ntotal probes=16\nsamplerate=1 MHz\nprobe12=servo\nunitsize=2\n"}};
  chunked(e, "logic-1", logic_samples(2, 16), 4097);
  const FileResult r = measure(session("wide.sr", e), "servo");
  EXPECT_EQ(r.pulses(), 5u);
  EXPECT_EQ(r.width.min() * r.timescale.fs_per_tick, 2100LL * 1'000'000'000);
  EXPECT_EQ(r.width.max(), r.width.min());
}

// An analog channel (float32 volts) goes through the analog edges as a
// scope's samples do; version 1 keeps the logic in one file.
TEST(SigrokSession, AnalogChannelsAndVersion1) {
  std::string volts;
  for (int i = 0; i < 100000; ++i) {
    const int t = i % 20000;
    const float v = t >= 100 && t < 1600 ? 5.0f : 0.0f;
    char b[4];
    std::memcpy(b, &v, 4);
    volts.append(b, 4);
  }
  std::map<std::string, std::string> e{
      {"version", "1"},
      {"metadata", "[device 1]\ncapturefile=logic-1\ntotal probes=8\nsamplerate=1 MHz\ntotal analog=1\nprobe1=D0\n"
                   "analog9=A0\nunitsize=1\n"},
      {"logic-1", logic_samples(1, 8)}};
  chunked(e, "analog-1-9", volts, 40000);
  const std::string f = session("analog.sr", e);
  const FileResult a = measure(f, "A0");
  EXPECT_EQ(a.pulses(), 5u);
  EXPECT_NEAR(seconds_from_femtos(a.width.mean() * a.timescale.fs_per_tick), 1.5e-3, 1e-9);
  ASSERT_TRUE(a.levels);
  EXPECT_NEAR(a.levels->high, 5.0, 1e-6);
  const FileResult d = measure(f, "D0");
  EXPECT_EQ(d.pulses(), 5u);
  EXPECT_EQ(d.width.min() * d.timescale.fs_per_tick, 1000LL * 1'000'000'000);
}

// What is not a session it reads says so, at the metadata's line.
TEST(SigrokSession, RefusesWhatItCannotRead) {
  EXPECT_NE(error_of(session("nometa.sr", {{"version", "2"}, {"logic-1-1", "x"}})).find("without a 'metadata' entry"),
            std::string::npos);
  EXPECT_NE(error_of(session("v9.sr", {{"version", "9"}, {"metadata", kMeta8}})).find("version '9'"), std::string::npos);
  const std::string beyond = session(
      "beyond.sr", {{"version", "2"}, {"metadata", "[device 1]\ncapturefile=logic-1\nsamplerate=1 MHz\nprobe9=X\nunitsize=1\n"},
                    {"logic-1-1", std::string(10, '\0')}});
  EXPECT_NE(error_of(beyond).find("beyond.sr:4: error: metadata: probe9 lies beyond unitsize 1"), std::string::npos)
      << error_of(beyond);
  const std::string rate = session("rate.sr", {{"version", "2"}, {"metadata", "[device 1]\nsamplerate=fast\nprobe1=X\n"}});
  EXPECT_NE(error_of(rate).find("samplerate 'fast'"), std::string::npos) << error_of(rate);
  const std::string nodata = session("nodata.sr", {{"version", "2"}, {"metadata", kMeta8}});
  EXPECT_NE(error_of(nodata, "C").find("no logic-1 or logic-1-1 data"), std::string::npos) << error_of(nodata, "C");
}

// A line's high stretches as logic samples: bit `bit` of each sample of
// `interval` that falls within one of `line`'s pulses set.
namespace {
void draw_samples(std::string& samples, const PulseTrain& line, Femtos interval, int bit) {
  for (const PlannedPulse& p : line.pulses)
    for (Femtos i = (p.rise + interval - 1) / interval; i * interval < p.fall && i < static_cast<Femtos>(samples.size()); ++i)
      samples[static_cast<std::size_t>(i)] |= static_cast<char>(1 << bit);
}
}  // namespace

// A Dynamixel bus in a session, as a logic analyser at 8 MHz records it:
// the packets are the ones the plan wrote, at its times. The line falls when
// the plan ends and the capture goes on 1 ms (the bus powered down before the
// recording stopped): said in a warning, and no collision, where it had been
// read as a byte whose stop bit was low (FAIL collision 1).
TEST(SigrokSession, ADynamixelBusAndItsLineLowAtTheEnd) {
  const Spec spec = load_spec(test::source_path("specs/corridor-dynamixel.toml"));
  const DynamixelPlan plan = plan_dynamixel(parse_schedule("0.06s state=3", "--schedule"), spec, {});
  const PulseTrain line = draw_line(plan);
  constexpr Femtos kSample = 125'000'000;  // 8 MHz
  const Femtos end = line.end + 1'000'000'000'000;
  std::string samples(static_cast<std::size_t>(end / kSample), '\0');
  draw_samples(samples, line, kSample, 0);
  ASSERT_EQ(samples.back(), 0);  // low at the end
  std::map<std::string, std::string> e{
      {"version", "2"},
      {"metadata", "[device 1]\ncapturefile=logic-1\ntotal probes=1\nsamplerate=8 MHz\nprobe1=DXL\nunitsize=1\n"}};
  chunked(e, "logic-1", samples, 1u << 16);
  const std::string f = session("bus.sr", e);
  SerialOptions o;
  const SerialResult r = check_serial(f, o, spec);
  EXPECT_EQ(r.capture.format, "sigrok-session");
  EXPECT_EQ(r.verdict(), "pass") << r.total();
  EXPECT_EQ(r.capture.framing_errors, 0u);
  EXPECT_EQ(r.instructions + r.statuses, plan.packets.size());
  EXPECT_EQ(r.goals, 3u);
  ASSERT_EQ(r.capture.warnings.list().size(), 1u);
  EXPECT_NE(r.capture.warnings.list()[0].message.find("DXL fell at 0.0620000 s and stayed low to the capture's end, 1.000 ms later"),
            std::string::npos)
      << r.capture.warnings.list()[0].message;
  // the status delay as planned: each status 500 µs after its instruction's end
  ASSERT_EQ(r.response.count(), 3u);
  EXPECT_NEAR(r.capture.timescale.seconds_f(r.response.mean()), 500e-6, 125e-9);
}

// A bus on two lines in a sigrok session: the controller's TX on probe 1,
// the servo's side on probe 2 (as a logic analyser on a board's TX and RX
// pins records it), 8 MHz, from the generator's plan with a dropped status
// on update 1. Read with --rx, every packet is where the plan put it, each
// status 500 µs after its instruction, and the missing one is the rule's.
TEST(SigrokSession, ADynamixelBusOnTwoLines) {
  const Spec spec = load_spec(test::source_path("specs/corridor-dynamixel.toml"));
  DynamixelImpairments impair;
  impair.drop_status = 1;
  const DynamixelPlan plan = plan_dynamixel(parse_schedule("0.06s state=3", "--schedule"), spec, impair, 0, false, true);
  const PulseTrain tx = draw_line(plan, 0), rx = draw_line(plan, 1);
  constexpr Femtos kSample = 125'000'000;  // 8 MHz
  const Femtos end = std::max(tx.end, rx.end) + 1'000'000'000'000;
  std::string samples(static_cast<std::size_t>(end / kSample), '\0');
  draw_samples(samples, tx, kSample, 0);
  draw_samples(samples, rx, kSample, 1);
  std::map<std::string, std::string> e{
      {"version", "2"},
      {"metadata", "[device 1]\ncapturefile=logic-1\ntotal probes=2\nsamplerate=8 MHz\nprobe1=TXD\nprobe2=RXD\nunitsize=1\n"}};
  chunked(e, "logic-1", samples, 1u << 16);
  const std::string f = session("bus2.sr", e);
  SerialOptions o;
  o.signal = "TXD";
  o.rx = "RXD";
  const SerialResult r = check_serial(f, o, spec);
  EXPECT_EQ(r.capture.format, "sigrok-session");
  EXPECT_EQ(r.capture.framing_errors, 0u);
  std::size_t statuses = 0;
  for (const auto& p : plan.packets) statuses += p.status;
  EXPECT_EQ(r.instructions, plan.packets.size() - statuses);
  EXPECT_EQ(r.statuses, statuses);
  EXPECT_EQ(r.statuses + 1, r.instructions);  // update 1's status was dropped
  EXPECT_EQ(r.goals, 3u);
  EXPECT_EQ(r.counts[static_cast<std::size_t>(SerialRule::status_delay)], 1u);  // the missing answer, the rule's
  ASSERT_EQ(r.response.count(), statuses);
  EXPECT_NEAR(r.capture.timescale.seconds_f(r.response.mean()), 500e-6, 125e-9);
}
