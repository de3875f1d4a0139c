// `servoscope decode` and `check` with a [dynamixel] spec: a serial servo's
// bus, decoded packet by packet and judged against its spec.
#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdlib.h>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "output_file.hpp"
#include "serial_command.hpp"
#include "servoscope/check/serial_check.hpp"
#include "servoscope/plot/goal_plot.hpp"
#include "servoscope/report/ci.hpp"
#include "servoscope/report/report_html.hpp"
#include "servoscope/report/serial_report.hpp"

namespace servoscope::cli {

double parse_baud(const std::string& text, const char* option) {
  std::string t;
  for (char c : text)
    if (c != ' ' && c != '_') t += c;
  for (const char* unit : {"baud", "bps", "bd", "Bd"})
    if (t.size() > std::strlen(unit) && t.ends_with(unit)) t.resize(t.size() - std::strlen(unit));
  double scale = 1;
  if (!t.empty() && (t.back() == 'k' || t.back() == 'K')) scale = 1e3, t.pop_back();
  else if (!t.empty() && t.back() == 'M') scale = 1e6, t.pop_back();
  char* end = nullptr;
  const double v = t.empty() ? 0 : std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !(v * scale >= 300) || v * scale > 1e8)
    throw CLI::ValidationError(option, "'" + text + "' is not a baud such as 1M, 57600 or 115.2k (300 bd to 100 Mbd)");
  return v * scale;
}

namespace {

struct DecodeOptions {
  std::string file, protocol = "dynamixel", format, signal, rx, baud, state_signal, json, gap;
  bool bytes = false;
};

// Each packet as it is decoded, straight to the output: a listing of any
// length in constant memory.
class Listing final : public SerialListener {
 public:
  Listing(std::FILE* out, bool json, bool bytes) : out_(out), json_(json), bytes_(bytes) {}
  void on_start(const SerialCapture& c) override { c_ = &c; }
  void on_packet(const dxl::Packet& p, int state) override {
    put((json_ ? packet_json(*c_, p, state) : packet_line(*c_, p, state)) + "\n");
  }
  void on_byte(const UartByte& b) override {
    if (!bytes_ || json_) return;
    put(fmt::format("{}:{}:   byte 0x{:02X} at {}{}\n", c_->file, b.line, b.value,
                    format_instant(b.start, c_->timescale, c_->shown_resolution()),
                    b.framing_error ? "  framing error (stop bit low)" : ""));
  }
  void on_glitch(Tick t, std::uint32_t line) override {
    if (json_) return;
    put(fmt::format("{}:{}: glitch at {}: the line was high again at the start bit's centre\n", c_->file, line,
                    format_instant(t, c_->timescale, c_->shown_resolution())));
  }
  void put(const std::string& s) { std::fwrite(s.data(), 1, s.size(), out_); }

 private:
  std::FILE* out_;
  bool json_, bytes_;
  const SerialCapture* c_ = nullptr;
};

// What decode and check both say of the capture: its lines, format and state.
SerialOptions capture_options(const std::string& signal, const std::string& rx, const std::string& format,
                              const std::string& state_signal) {
  SerialOptions s;
  s.signal = signal;
  s.rx = rx;
  s.format = format;
  s.state_signal = state_signal;
  return s;
}

int run_decode(const DecodeOptions& o) {
  SerialOptions s = capture_options(o.signal, o.rx, o.format, o.state_signal);
  if (!o.baud.empty()) s.baud = parse_baud(o.baud, "--baud");
  if (!o.gap.empty()) s.gap = parse_duration(o.gap, "--gap");
  if (o.json.empty()) {
    std::cout.flush();
    Listing l(stdout, false, o.bytes);
    const SerialCapture c = read_serial(o.file, s, l);
    std::fflush(stdout);
    for (const auto& w : c.warnings.list()) std::cerr << w.to_string() << "\n";
    std::cout << decode_summary(c) << "\n";
    return 0;
  }
  // JSON Lines: a packet a line, then the summary (a consumer streams it)
  OutputFile out(o.json);
  Listing l(out.stream(), true, false);
  const SerialCapture c = read_serial(o.file, s, l);
  l.put("{\"summary\": " + decode_summary_json(c) + "}\n");
  out.commit();
  for (const auto& w : c.warnings.list()) std::cerr << w.to_string() << "\n";
  return 0;
}

}  // namespace

int run_serial_check(const SerialCheckRequest& q) {
  const SerialOptions s = capture_options(q.signal, q.rx, q.format, q.state_signal);
  OutputFile json, junit;
  if (!q.json.empty()) json = OutputFile(q.json);
  if (!q.junit.empty()) junit = OutputFile(q.junit);
  std::ofstream summary;
  if (!q.summary.empty()) {
    summary.open(q.summary, std::ios::app);
    if (!summary) throw InputError({q.summary, 0, 0}, std::string("cannot write the summary: ") + std::strerror(errno));
  }
  const char* ws = std::getenv("GITHUB_WORKSPACE");
  // plots: into --plot DIR, or, for --html only, a scratch folder removed after
  namespace fs = std::filesystem;
  OutputFile html;
  if (!q.html.empty()) html = OutputFile(q.html);
  std::string scratch;
  if (!q.html.empty() && q.plot_dir.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "servoscope-html-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw InputError({q.html, 0, 0}, "cannot make a temporary folder for the plots");
    scratch = tmpl;
  }
  struct Cleanup {
    std::string d;
    ~Cleanup() {
      std::error_code ec;
      if (!d.empty()) fs::remove_all(d, ec);
    }
  } cleanup{scratch};
  const std::string plot_dir = q.plot_dir.empty() ? scratch : q.plot_dir;
  if (!plot_dir.empty()) find_gnuplot();  // before the work: a missing gnuplot is said at once
  std::vector<SerialResult> results;
  std::vector<std::string> svgs;
  bool failed = false, errors = false;
  std::string json_text = "{\"protocol\": \"dynamixel\", \"files\": [";
  std::ostringstream xml;
  JunitCounts counts;
  for (std::size_t i = 0; i < q.files.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    SerialResult r;
    GoalRecorder rec;
    try {
      r = check_serial(q.files[i], s, q.spec, q.max_violations, plot_dir.empty() ? nullptr : &rec, q.world);
    } catch (const InputError& e) {
      print_error(e.what());
      if (q.annotate) std::cout << github_command("error", e.where(), "servoscope: cannot read", e.message(), ws ? ws : "");
      errors = true;
      continue;
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    failed = failed || !r.passed();
    if (!q.quiet && !json.is_stdout()) write_serial_text(std::cout, r, q.spec, q.max_lines);
    json_text += (json_text.back() == '[' ? "\n" : ",\n") + serial_json(r, q.spec);
    if (junit.is_open()) counts.add(write_serial_junit_suite(xml, r, q.spec, secs));
    if (q.annotate) write_serial_annotations(std::cout, r, 10, ws ? ws : "");
    if (summary.is_open()) write_serial_markdown(summary, r, q.spec);
    if (!plot_dir.empty()) {
      const std::string svg = (fs::path(plot_dir) / (fs::path(r.capture.file).stem().string() + "-goals.svg")).string();
      render_goal_timeline(r, rec, q.spec, svg);
      if (!q.plot_dir.empty() && !q.quiet && !json.is_stdout()) std::cout << "plot: " << svg << "\n";
      if (html.is_open()) {
        std::ifstream in(svg);
        std::stringstream text;
        text << in.rdbuf();
        svgs.push_back(text.str());
      }
    }
    if (html.is_open()) results.push_back(std::move(r));
  }
  json_text += fmt::format("\n], \"verdict\": \"{}\"}}\n", errors ? "error" : failed ? "fail" : "pass");
  if (json.is_open()) {
    json.write(json_text);
    json.commit();
  }
  if (html.is_open()) {
    std::ostringstream page;
    write_serial_html(page, results, q.spec, svgs);
    html.write(page.str());
    html.commit();
    if (!q.quiet && !json.is_stdout()) std::cout << "html report: " << q.html << "\n";
  }
  if (junit.is_open()) {
    std::ostringstream doc;
    write_serial_junit(doc, xml.str(), counts);
    junit.write(doc.str());
    junit.commit();
  }
  return errors ? 2 : failed ? 1 : 0;
}

Run setup_decode(CLI::App& app) {
  auto o = std::make_shared<DecodeOptions>();
  app.add_option("file", o->file, "The capture: VCD, logic-analyser CSV or session, scope CSV (- for standard input).")->required();
  app.add_option("--protocol", o->protocol, "The protocol on the line: dynamixel (Protocol 1.0, 8N1).")
      ->capture_default_str()
      ->check(CLI::IsMember({"dynamixel"}));
  app.add_option("--signal,-s", o->signal,
                 "The data line (1 bit), or a firmware's USART data register traced by simavr (8 bits, UDR0).\n"
                 "Default: the only 1-bit signal, else a USART data register (UDR0) when there is one.");
  app.add_option("--rx", o->rx, "The servo's side on a line of its own (probes on a controller's TX and RX pins):\n"
                                "--signal is then the controller's, and each line says its packets' direction.");
  app.add_option("--format", o->format, "Capture format instead of detecting it (see `servoscope formats`).");
  app.add_option("--baud", o->baud, "The line's baud (1M, 57600, 115.2k). Default: measured from the shortest bit; "
                                    "1M for a register trace.");
  app.add_option("--state-signal", o->state_signal, "A signal holding the Para-analyzer state (PORTD): each packet shows it.");
  app.add_option("--gap", o->gap, "The longest pause inside one packet before it counts as cut short (default 16 byte times).");
  app.add_flag("--bytes", o->bytes, "Also list every byte, with its framing.");
  app.add_option("--json", o->json, "Write JSON Lines instead: an object a packet, then {\"summary\": …} (- for standard output).");
  app.footer(
      "Each packet: where it starts (file:line, time), its direction (-> instruction, <- status, told by the\n"
      "timing: a packet from the addressed ID within 2 ms of the instruction is its answer), the ID, the\n"
      "instruction with the registers it writes (positions also in degrees, 0..1023 = 0..300°), or the\n"
      "status's error bits by name, and any problem (checksum, truncated, malformed, garbled).\n"
      "Examples:\n"
      "  servoscope decode bus.vcd --protocol dynamixel --baud 1M\n"
      "  servoscope decode corridor-dxl.vcd --signal UDR0 --state-signal PORTD --json packets.jsonl");
  return [o] { return run_decode(*o); };
}

}  // namespace servoscope::cli
