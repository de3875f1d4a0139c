// servoscope diff BASE NEW: did this change move the timing?
#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "output_file.hpp"
#include "servoscope/check/diff.hpp"
#include "servoscope/plot/file_plots.hpp"
#include "servoscope/plot/plot_data.hpp"
#include "servoscope/report/ci.hpp"
#include "servoscope/report/diff_report.hpp"

namespace servoscope::cli {
namespace {

struct DiffOptions {
  std::string base, now, spec, rx;
  CaptureOptions capture;
  std::string state_signal, states, sensors;
  bool infer_states = false;
  std::string clock = "16MHz";
  std::string json, junit, annotations = "auto", plot;
  bool all = false, quiet = false;
};

// A run's JSON (check --json) or a capture: JSON when its first non-blank
// byte opens an object or an array, as no capture format does.
bool is_run_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  while (in.get(c))
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return c == '{' || c == '[';
  return false;
}

// A run's figures; a capture's result and plot data too, for --plot.
struct RunRead {
  std::vector<RunFigures> figures;
  std::optional<FileResult> result;
  std::unique_ptr<PlotRecorder> recorder;
};

RunRead read_run(const std::string& path, AnalysisOptions a, bool plot) {
  RunRead r;
  if (path != "-" && is_run_json(path)) {
    if (plot) throw InputError({path, 0, 0}, "--plot needs both runs as captures: the JSON of a run holds no pulses to draw");
    r.figures = load_run_json(path);
    return r;
  }
  if (plot) {
    r.recorder = std::make_unique<PlotRecorder>(a.spec);
    a.listener = r.recorder.get();
  }
  r.result = analyse(path, a);
  r.figures = {run_figures(*r.result)};
  return r;
}

// One signal each: compared whatever their names; else signal by signal.
std::vector<SignalDiff> pair_runs(const DiffOptions& o, const std::vector<RunFigures>& base,
                                  const std::vector<RunFigures>& now, const Spec& limits) {
  if (base.size() == 1 && now.size() == 1) return {diff_runs(base[0], now[0], limits)};
  std::vector<SignalDiff> diffs;
  for (const auto& n : now) {
    const RunFigures* b = nullptr;
    for (const auto& c : base)
      if (c.signal == n.signal && (!b || c.file == n.file)) b = &c;
    if (!b) throw InputError({o.base, 0, 0}, fmt::format("holds no signal '{}' of {} to compare it with", n.signal, o.now));
    diffs.push_back(diff_runs(*b, n, limits));
  }
  if (base.size() != now.size())
    std::fprintf(stderr, "servoscope: warning: %s holds %zu signals, %s %zu: the signals of %s are compared\n", o.base.c_str(),
                 base.size(), o.now.c_str(), now.size(), o.now.c_str());
  return diffs;
}

// A Dynamixel bus, each run a capture checked against its [dynamixel] spec.
std::vector<SignalDiff> diff_bus_runs(const DiffOptions& o, const Spec& spec) {
  if (!o.plot.empty())
    throw CLI::ValidationError("--plot", "overlays pulse widths; a bus's goal positions are drawn by `servoscope plot FILE --spec SPEC`");
  if (!o.states.empty() || !o.sensors.empty() || o.infer_states)
    throw CLI::ValidationError("--states", "a bus's states come from a state signal of its capture (--state-signal)");
  SerialOptions so;
  so.signal = o.capture.signal;
  so.format = o.capture.format;
  so.rx = o.rx;
  so.state_signal = o.state_signal;
  so.analog = analysis_options(o.capture).analog;
  // a capture, or the JSON `check --json` wrote for one
  // (a JSON of several captures gives the one the other run names)
  auto figures = [&](const std::string& f, const std::string& other) {
    return f != "-" && is_run_json(f) ? load_bus_json(f, other) : bus_figures(check_serial(f, so, spec));
  };
  const BusFigures base = figures(o.base, o.now);
  return {diff_buses(base, figures(o.now, o.base), spec)};
}

int run(const DiffOptions& o) {
  if (o.base == "-" && o.now == "-") throw CLI::ValidationError("diff", "standard input (-) can be read once: give one of the runs as a file");
  std::optional<Spec> spec;
  if (!o.spec.empty()) spec = load_spec(o.spec);
  const Spec limits = spec ? *spec : Spec{};  // no spec: the [regression] defaults
  const bool bus = spec && spec->dynamixel;
  if (!bus && !o.rx.empty()) throw CLI::ValidationError("--rx", "is a Dynamixel bus's second line: give a spec with [dynamixel]");
  AnalysisOptions a = analysis_options(o.capture);
  a.spec = spec ? &*spec : nullptr;
  a.state_signal = o.state_signal;
  a.states_log = o.states;
  a.sensors_log = o.sensors;
  a.infer_states = o.infer_states;
  a.clock_hz = parse_clock(o.clock, "--clock");
  OutputFile json, junit;
  if (!o.json.empty()) json = OutputFile(o.json);
  if (!o.junit.empty()) junit = OutputFile(o.junit);
  const bool annotate = annotations_wanted(o.annotations, o.quiet, o.json == "-");  // a conflict is refused before any work
  if (!o.plot.empty() && !bus) check_plot_directory(o.plot);
  std::vector<SignalDiff> diffs;
  RunRead base_run, now_run;
  if (bus) {
    diffs = diff_bus_runs(o, *spec);
  } else {
    base_run = read_run(o.base, a, !o.plot.empty());
    now_run = read_run(o.now, a, !o.plot.empty());
    diffs = pair_runs(o, base_run.figures, now_run.figures, limits);
  }
  bool regression = false;  // or a diff that cannot tell: exit 1 either way
  for (const auto& d : diffs) regression = regression || d.regression || d.uncertain();
  if (!o.quiet && !json.is_stdout()) {
    const std::string from = spec ? " (" + o.spec + " [regression])" : " (defaults; a spec's [regression] sets them)";
    if (bus)
      std::cout << fmt::format("limits{}: goal positions exact, update period ±{:g} µs, update jitter +{:g} µs\n", from,
                               seconds_from_femtos(limits.max_mean_shift) * 1e6,
                               seconds_from_femtos(limits.max_jitter_increase) * 1e6);
    else
      std::cout << fmt::format("limits{}: mean width ±{:g} µs, shortest and longest ±{:g} µs, period jitter +{:g} µs\n", from,
                               seconds_from_femtos(limits.max_mean_shift) * 1e6,
                               seconds_from_femtos(limits.max_extreme_shift) * 1e6,
                               seconds_from_femtos(limits.max_jitter_increase) * 1e6);
    write_diff_text(std::cout, diffs, o.all);
  }
  if (json.is_open()) {
    json.write(json_diff(diffs) + "\n");
    json.commit();
  }
  if (junit.is_open()) {
    std::ostringstream x;
    write_diff_junit(x, diffs);
    junit.write(x.str());
    junit.commit();
  }
  if (annotate) {
    const char* ws = std::getenv("GITHUB_WORKSPACE");
    write_diff_annotations(std::cout, diffs, ws ? ws : "");
  }
  if (!o.plot.empty()) {
    draw_width_overlay(*base_run.result, *base_run.recorder, *now_run.result, *now_run.recorder, a.spec, o.plot);
    if (!o.quiet && !json.is_stdout()) std::cout << "plot: " << o.plot << "\n";
  }
  return regression ? 1 : 0;
}

}  // namespace

Run setup_diff(CLI::App& app) {
  auto o = std::make_shared<DiffOptions>();
  app.add_option("BASE", o->base, "The earlier run: a capture, or the JSON `servoscope check --json` wrote for it.")->required();
  app.add_option("NEW", o->now, "The run to judge against it: a capture or such a JSON (- reads standard input).")->required();
  app.add_option("--spec", o->spec,
                 "Spec: its [regression] table sets the limits (default: mean width ±2 µs, shortest and longest\n"
                 "±5 µs, period jitter +1 µs), and captures are checked against it (the states' windows, violations).");
  add_capture_options(app, o->capture);
  auto* g = app.add_option_group("states", "The Para-analyzer state of each pulse, for captures (as check takes it):");
  g->add_option("--state-signal", o->state_signal, "A signal of the capture holding the state number (PORTD).");
  g->add_option("--states", o->states, "A log of time_s,state rows.");
  g->add_option("--sensors", o->sensors, "A log of the six ultrasonic distances: the states are computed from it.");
  g->add_flag("--infer-states", o->infer_states, "Classify each pulse to the state whose window holds it.");
  app.add_option("--rx", o->rx, "A [dynamixel] spec: the servo's side on a line of its own (--signal is the controller's).");
  app.add_option("--clock", o->clock, "The MCU clock, for timer registers traced in a VCD (default 16MHz).");
  app.add_option("--json", o->json, "Write the comparison as JSON to this file (- for standard output).");
  app.add_option("--junit", o->junit, "Write JUnit XML: a testcase per judged figure, per signal and state.");
  app.add_option("--annotations", o->annotations, "github: a GitHub error annotation per regression; auto (default): in GitHub Actions; none.")
      ->check(CLI::IsMember({"auto", "github", "none"}))
      ->capture_default_str();
  app.add_option("--plot", o->plot, "Overlay the two runs' width timelines (.svg, .png or .pdf; both runs captures; gnuplot).");
  app.add_flag("--all", o->all, "Print every figure of every state, not only the mean widths and the regressions.");
  app.add_flag("--quiet,-q", o->quiet, "Print nothing but errors; the exit status tells.");
  app.footer(
      "Compares two runs of the same firmware: per signal and, when the states are known in both, per\n"
      "Para-analyzer state, the shift of the mean, shortest and longest width, the change of the period's\n"
      "jitter, and violations that appeared or vanished. With states, widths are judged per state: a moved\n"
      "table entry is that state's regression. A state one run shows and the other does not is a regression\n"
      "too: its timing can no longer be shown unchanged.\n"
      "Examples:\n"
      "  servoscope check old.vcd --spec specs/corridor-robot.toml --state-signal PORTD --json base.json\n"
      "  servoscope diff base.json new.vcd --spec specs/corridor-robot.toml --state-signal PORTD\n"
      "A run with no pulse, or whose evidence check doubted (its verdict uncertain), cannot show that\n"
      "nothing moved: the diff then says CANNOT TELL and why.\n"
      "With a [dynamixel] spec the runs are captures of the bus, or check's JSON of one: the goal\n"
      "positions (per state with a state signal; any change is a regression), the update period's mean\n"
      "and jitter, and new violations of each bus rule are compared (without a state signal only the\n"
      "run's extremes, so it cannot tell that nothing moved):\n"
      "  servoscope diff old.vcd new.vcd --spec specs/corridor-dynamixel.toml --signal UDR0 --state-signal PORTD\n"
      "Exit status: 0 no regression on sound evidence, 1 a regression or cannot tell, 2 a run that cannot be read.");
  return [o] { return run(*o); };
}

}  // namespace servoscope::cli
