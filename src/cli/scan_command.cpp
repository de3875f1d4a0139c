#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "servoscope/check/scan.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope::cli {

Run setup_scan(CLI::App& app) {
  struct Options {
    std::string file, spec, json;
    CaptureOptions capture;
  };
  auto o = std::make_shared<Options>();
  app.add_option("FILE", o->file, "Capture to scan (- reads standard input).")->required();
  app.add_option("--spec", o->spec, "Judge \"looks like a servo\" by this spec's pulse and period ranges.");
  app.add_option("--json", o->json, "Write the channels as JSON to this file (- for standard output).");
  add_capture_options(app, o->capture);
  app.footer(
      "Every 1-bit signal (every channel of a CSV or a sigrok session) is measured in one pass: pulses,\n"
      "frequency, width range, duty, and whether it looks like a servo signal — three pulses at least, all\n"
      "widths within the spec's pulse range and the mean period within its period range (without --spec:\n"
      "0.5–2.5 ms every 10–30 ms). `check` and `measure` use the same test to choose the channel when\n"
      "--signal is not given and a capture has several.\n"
      "Example:\n  servoscope scan ../shared/real-captures/saleae-pwm/pwmtest_snippet.sr");
  return [o] {
    std::optional<Spec> spec;
    if (!o->spec.empty()) spec = load_spec(o->spec);
    AnalysisOptions a = analysis_options(o->capture);
    a.spec = spec ? &*spec : nullptr;
    OutputFile json;
    if (!o->json.empty()) json = OutputFile(o->json);
    auto progress = TerminalProgress::make({o->file}, false);
    a.progress = progress.get();
    const ScanResult r = scan_capture(o->file, a);
    progress.reset();
    if (json.is_open()) {
      json.write(json_scan(r) + "\n");
      json.commit();
    }
    if (!json.is_stdout()) write_scan_text(std::cout, r);
    return 0;
  };
}

}  // namespace servoscope::cli
