// The layouts `generate` writes, held to the instruments' own: each line the
// generator writes for a header is compared, field by field with numbers
// blanked, with the line the instrument writes — as quoted in
// ../shared/reference/capture-formats.md and as found in the real exports of
// ../shared/real-captures/. The truth here is not servoscope's reader: a
// layout that servoscope reads back but no instrument writes fails.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <sstream>
#include <vector>

#include "support.hpp"
#include "text_match.hpp"

using namespace servoscope::test;
namespace fs = std::filesystem;

namespace {

std::string reference(const std::string& name) {
  const fs::path p = fs::path(SERVOSCOPE_SOURCE_DIR) / ".." / "shared" / "reference" / name;
  return fs::exists(p) ? read_file(p.string()) : std::string();
}

std::vector<std::string> lines_of(const std::string& text, std::size_t max = 60) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; out.size() < max && std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    out.push_back(l);
  }
  return out;
}

// A line's shape: its fields (split at `sep`, blanks trimmed) with every
// number in them written N, so "Record Length,2.500000e+03,,  -0.025," and
// "Record Length,9.100000e+01,,  -0.001," have the same shape.
std::vector<std::string> shape(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  for (std::size_t b = 0;;) {
    const auto e = line.find(sep, b);
    std::string f = line.substr(b, e == std::string::npos ? std::string::npos : e - b);
    const auto fb = f.find_first_not_of(" \t"), fe = f.find_last_not_of(" \t");
    f = fb == std::string::npos ? "" : f.substr(fb, fe - fb + 1);
    out.push_back(servoscope::test::replace(f, R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)", "N"));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

// The backticked snippet of the reference that starts with `prefix`.
std::string quoted(const std::string& doc, const std::string& prefix) {
  const auto at = doc.find("`" + prefix);
  if (at == std::string::npos) return "";
  const auto end = doc.find('`', at + 1);
  return doc.substr(at + 1, end - at - 1);
}

std::string generated(const std::string& to) {
  const std::string out = (temp_dir() / fmt::format("layout.{}", to)).string();
  auto r = run_servoscope(fmt::format("generate --spec specs/hobby-servo-180.toml --schedule '45ms angle=90' --to {} "
                                      "--sample-interval 500us -o '{}'",
                                      to, out));
  EXPECT_EQ(r.status, 0) << r.err;
  return read_file(out);
}

// Field i of both shapes is the same for the first `n` fields (n = 0: all,
// and the same number of fields).
void same_shape(const std::vector<std::string>& ours, const std::vector<std::string>& theirs, std::size_t n,
                const std::string& what) {
  if (n == 0) {
    EXPECT_EQ(ours, theirs) << what;
    return;
  }
  ASSERT_GE(ours.size(), n) << what;
  ASSERT_GE(theirs.size(), n) << what;
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(ours[i], theirs[i]) << what << ", field " << i + 1;
}

struct Quote {
  std::size_t line;    // of the generated file, from 0
  std::string prefix;  // the quoted line of capture-formats.md that starts so
  std::size_t fields;  // fields compared (0: all; fewer where the quote has two channels and ours one)
  char sep = ',';
};

}  // namespace

TEST(GeneratedLayouts, MatchTheLinesInstrumentsWrite) {
  const std::string doc = reference("capture-formats.md");
  if (doc.empty()) GTEST_SKIP() << "../shared/reference/capture-formats.md is not beside this checkout";
  const std::vector<std::pair<std::string, std::vector<Quote>>> cases{
      {"tek-tds",
       {{0, "Record Length,", 0}, {1, "Sample Interval,", 0}, {20, ",,,-00.", 0}}},
      {"rigol", {{0, "X,CH1,Start,Increment,", 0}, {1, "Sequence,Volt,", 0}, {2, "0,-4.00e-01,", 0}}},
      {"siglent", {{0, "Record Length,Analog:", 0}, {1, "Sample Interval,CH1:", 0}}},
      {"keysight", {{0, "x-axis,1,2", 2}, {1, "second,Volt,Volt", 2}, {2, "-1.00000E-06,", 2}}},
      {"picoscope", {{0, "Time,Channel A", 0}, {1, "(ms),(V)", 0}}},
      {"saleae", {{0, "Time [s],Channel 0,Channel 1", 2}, {1, "10.706393247,1,1", 2}}},
      {"tek-mdo", {{0, "Model,", 1}, {8, "Sample Interval,2e-08", 0}, {9, "Record Length,100000", 0}}},
  };
  for (const auto& [to, quotes] : cases) {
    const auto ours = lines_of(generated(to));
    for (const Quote& q : quotes) {
      const std::string theirs = quoted(doc, q.prefix);
      ASSERT_FALSE(theirs.empty()) << "capture-formats.md no longer quotes a line starting " << q.prefix;
      ASSERT_LT(q.line, ours.size()) << to;
      same_shape(shape(ours[q.line], q.sep), shape(theirs, q.sep), q.fields,
                 fmt::format("{} line {}: ours '{}', the instrument's '{}'", to, q.line + 1, ours[q.line], theirs));
    }
  }
  // PicoScope: an empty line between the units and the data
  EXPECT_EQ(lines_of(generated("picoscope"))[2], "");
  // sigrok and DSView state their rate in the comment header, as quoted
  const auto sigrok = generated("sigrok"), dsview = generated("dsview");
  EXPECT_NE(sigrok.find("; Samplerate: "), std::string::npos);
  EXPECT_NE(quoted(doc, "; Samplerate: ").size(), 0u);
  EXPECT_NE(dsview.find("; Sample rate: "), std::string::npos);
  EXPECT_NE(quoted(doc, "; Sample rate: ").size(), 0u);
  // LTspice: tab separated, "time" then V(node)
  const auto lt = shape(lines_of(generated("ltspice"))[0], '\t');
  ASSERT_EQ(lt.size(), 2u);
  EXPECT_EQ(lt[0], "time");
  EXPECT_TRUE(lt[1].starts_with("V(") && lt[1].ends_with(")")) << lt[1];
}

// The real exports: a Keysight InfiniiVision single-channel record and a
// Tektronix MDO4104C record. Ours must have their header lines, key by key
// and in their order, with one field per channel.
TEST(GeneratedLayouts, MatchRealExports) {
  const std::string real = real_captures();
  if (real.empty()) GTEST_SKIP() << "../shared/real-captures is not beside this checkout";
  {
    const auto theirs = lines_of(read_file(real + "/agilent-mso7034a/scope_16_1.csv"), 3);
    const auto ours = lines_of(generated("keysight"), 3);
    for (std::size_t i = 0; i < 3; ++i)
      same_shape(shape(ours[i]), shape(theirs[i]), 0, fmt::format("keysight line {}: '{}' vs '{}'", i + 1, ours[i], theirs[i]));
  }
  {
    // RTC.csv has two channels: each header line has one more field than ours
    auto theirs = lines_of(read_file(real + "/tektronix-mdo4104c/RTC.csv"), 22);
    auto ours = lines_of(generated("tek-mdo"), 22);
    std::size_t time_row = 0;
    for (; time_row < theirs.size() && !theirs[time_row].starts_with("TIME"); ++time_row) {
      ASSERT_LT(time_row, ours.size());
      const auto t = shape(theirs[time_row]), o = shape(ours[time_row]);
      EXPECT_EQ(o.empty() ? "" : o[0], t.empty() ? "" : t[0]) << "MDO header line " << time_row + 1;
      if (t.size() >= 2 && !t[1].empty() && o.size() >= 2 && time_row > 2) {
        // the value of the first channel: a number where theirs is one (Model
        // and Firmware Version differ by instrument, and so do Gating's words)
        EXPECT_EQ(o[1] == "N", t[1] == "N") << "MDO header line " << time_row + 1 << ": " << ours[time_row];
      }
    }
    ASSERT_LT(time_row, theirs.size());
    EXPECT_EQ(ours[time_row], "TIME,CH1");
    same_shape(shape(ours[time_row + 1]), shape(theirs[time_row + 1]), 2, "MDO first data row");
  }
}
