#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "servoscope/generate/waveform.hpp"
#include "servoscope/read/formats.hpp"

namespace servoscope::cli {
namespace {

// Keeps the header and asks for no body: the reader stops after it.
class HeaderOnly final : public CaptureSink {
 public:
  CaptureHeader header;
  std::vector<Probe> on_header(const CaptureHeader& h) override {
    header = h;
    return {};
  }
  void on_value(std::size_t, Tick, Value, std::uint32_t) override {}
  void on_start(Tick) override {}
  void on_end(Tick, Tick) override {}
};

}  // namespace

void print_error(const std::string& message) { std::cerr << message << "\n"; }

Run setup_signals(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>();
  app.add_option("FILE", *file, "Capture to list (- reads standard input).")->required();
  app.add_option("--format", *format, "Capture format instead of detecting it.");
  return [file, format] {
    HeaderOnly h;
    Warnings w;
    std::string fmt_id = read_capture(*file, *format, h, w);
    fmt::print("{}: {}, timescale {}, {} variables\n", *file, fmt_id, h.header.timescale.to_string(),
               h.header.vars.size());
    fmt::print("  {:<40} {:>5}  {:<8} {:<6} {}\n", "name (for --signal)", "bits", "type", "id", "line");
    for (auto& v : h.header.vars) {
      std::string name = v.path;
      if (v.msb >= 0 && v.width > 1) name += fmt::format("[{}:{}]", v.msb, v.lsb);
      fmt::print("  {:<40} {:>5}  {:<8} {:<6} {}\n", name, v.width, v.type, v.id, v.line);
    }
    for (auto& x : w.list()) std::cerr << x.to_string() << "\n";
    return 0;
  };
}

Run setup_formats(CLI::App&) {
  return [] {
    for (auto& f : known_formats()) fmt::print("{:<12} {:<10} {}\n", f.id, f.extensions, f.description);
    std::string written;
    for (const auto& w : wave_formats()) written += (written.empty() ? "" : ", ") + std::string(w.name);
    fmt::print("\nservoscope generate --to writes: {}\n", written);
    return 0;
  };
}

}  // namespace servoscope::cli
