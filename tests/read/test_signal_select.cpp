#include <gtest/gtest.h>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/read/signal_select.hpp"

using namespace servoscope;

namespace {
CaptureHeader header() {
  CaptureHeader h;
  auto add = [&](std::string id, std::string name, std::string path, std::uint32_t width, std::uint32_t sig,
                 int msb = -1, int lsb = -1) {
    VarInfo v;
    v.id = id;
    v.name = name;
    v.path = path;
    v.width = width;
    v.signal = sig;
    v.msb = msb;
    v.lsb = lsb;
    h.vars.push_back(v);
  };
  add("!", "OC1A", "logic.OC1A", 1, 0);
  add("\"", "PORTD", "logic.PORTD", 8, 1);
  add("#", "bus", "tb.bus", 8, 2, 15, 8);
  add("$", "clk", "tb.clk", 1, 3);
  add("$", "clk", "tb.dut.clk", 1, 3);  // same id: one signal
  add("%", "clk", "tb.other.clk", 1, 4);
  h.signal_count = 5;
  return h;
}

std::string error(std::string_view q) {
  try {
    select_signal(header(), "f.vcd", q);
  } catch (const InputError& e) {
    return e.message();
  }
  return "no error";
}
}  // namespace

TEST(SignalSelect, ByNamePathSuffixAndId) {
  EXPECT_EQ(select_signal(header(), "f", "OC1A").probe.signal, 0u);
  EXPECT_EQ(select_signal(header(), "f", "logic.OC1A").probe.signal, 0u);
  EXPECT_EQ(select_signal(header(), "f", "dut.clk").probe.signal, 3u);
  EXPECT_EQ(select_signal(header(), "f", "other.clk").probe.signal, 4u);
  EXPECT_EQ(select_signal(header(), "f", "id:%").probe.signal, 4u);
}

TEST(SignalSelect, BitOfAVectorFollowsItsDeclaredRange) {
  auto c = select_signal(header(), "f", "PORTD[1]");
  EXPECT_EQ(c.probe.signal, 1u);
  EXPECT_EQ(c.probe.bit, 1);
  EXPECT_EQ(c.display, "logic.PORTD[1]");
  auto b = select_signal(header(), "f", "bus[9]");  // [15:8]
  EXPECT_EQ(b.probe.bit, 1);
  EXPECT_EQ(error("bus[3]"), "'bus' has no bit 3: tb.bus[15:8] id:#");
}

TEST(SignalSelect, ExplainsWhatWentWrong) {
  EXPECT_EQ(error("clk"),
            "'clk' names 2 different signals; give a longer path or an id:\n  tb.clk id:$\n  tb.other.clk id:%");
  EXPECT_EQ(error("PORTD"), "'PORTD' is 8 bits wide; choose one bit, e.g. --signal 'PORTD[0]'");
  EXPECT_NE(error("nope").find("no signal 'nope' in this capture; it has:\n  logic.OC1A id:!"), std::string::npos);
  EXPECT_NE(error("").find("3 1-bit signals in this capture; choose one with --signal:"), std::string::npos);
}

TEST(SignalSelect, TheOnlyOneBitSignalIsTheDefault) {
  CaptureHeader h = header();
  h.vars.resize(2);
  h.signal_count = 2;
  EXPECT_EQ(select_signal(h, "f", "").display, "logic.OC1A");
}
