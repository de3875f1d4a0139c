#include "servoscope/plot/file_plots.hpp"

#include <fmt/format.h>

#include <cctype>
#include <filesystem>

#include "servoscope/read/sensor_log.hpp"

namespace servoscope {

namespace fs = std::filesystem;

std::string plot_path(const std::string& out, PlotKind kind, bool several_kinds, const std::string& file,
                      bool several_files, const std::string& signal) {
  fs::path p(out);
  std::string stem = p.stem().string();
  // appended piece by piece: GCC 12's -Wrestrict misfires on "-" + string at -O2
  if (several_files) stem.append("-").append(fs::path(file).stem().string());
  if (!signal.empty()) {
    stem += "-";
    for (char c : signal) stem += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  }
  if (several_kinds) stem.append("-").append(plot_kind_name(kind));
  return (p.parent_path() / (stem + p.extension().string())).string();
}

bool plot_applies(PlotKind kind, const FileResult& r, const Spec* spec) {
  switch (kind) {
    // sampled volts: edges taken from levels (a logic CSV's time column may
    // be coarser than its ticks too, and has no samples to draw)
    case PlotKind::zoom: return r.levels.has_value() && r.pulses() > 0;
    case PlotKind::lattice: return spec && !spec->states.empty();
    case PlotKind::horn: return spec && spec->servo && r.pulses() > 0;
    case PlotKind::path: return r.displacement && r.displacement->poses > 0;
    default: return true;
  }
}

namespace {

// The pulse to zoom on: at --zoom-at, else the first violation of a width
// rule, else the first pulse.
std::pair<Tick, Tick> zoom_pulse(const PlotRequest& req, const FileResult& r, const PlotRecorder& rec) {
  if (req.zoom_at >= 0) return {req.zoom_at, -1};
  for (const auto& v : r.violations.kept())
    if (v.rule == Rule::pulse_width || v.rule == Rule::state_width) return {v.at, v.at + v.measured};
  return {rec.first_pulse.rise, rec.first_pulse.fall};
}

}  // namespace

std::vector<std::string> draw_plots(const PlotRequest& req, const FileResult& r, const PlotRecorder& rec, const Spec* spec,
                                    const AnalysisOptions& analysis, const std::string& out, bool several_files,
                                    bool several_signals) {
  std::vector<std::string> written;
  PlotContext c;
  c.result = &r;
  c.recorder = &rec;
  c.spec = spec;
  std::optional<PulseZoom> zoom;
  for (PlotKind k : req.kinds) {
    if (!plot_applies(k, r, spec)) {
      if (!req.explicit_kinds) continue;
      throw PlotError(k == PlotKind::zoom
                          ? fmt::format("{}: the zoom plot needs a scope capture with pulses ({} has edges only, or no pulse)",
                                        r.file, r.format)
                          : k == PlotKind::horn ? fmt::format("the horn plot needs a spec with a [servo] table, and pulses")
                          : k == PlotKind::path ? fmt::format("the path plot needs the robot's track: check --world WORLD.toml")
                                                : fmt::format("the lattice plot needs a spec with [[state]] entries"));
    }
    if (k == PlotKind::zoom && !zoom) {
      auto [rise, fall] = zoom_pulse(req, r, rec);
      if (fall < 0) {
        // --zoom-at: find that pulse with a pass that stops at it
        struct Find final : PulseListener {
          Tick at;
          Pulse found;
          bool have = false;
          void on_start(const std::string&, Timescale) override {}
          void on_pulse(const Pulse& p) override {
            if (!have && p.rise >= at) found = p, have = true;
          }
        } f;
        f.at = rise;
        AnalysisOptions a = measurement_only(analysis);
        a.signal = r.signal;  // this result's, of the several a run may check
        a.listener = &f;
        analyse(r.file, a);
        if (!f.have) throw PlotError(fmt::format("{}: no pulse rises at or after --zoom-at {}", r.file, req.zoom_at_text));
        rise = f.found.rise, fall = f.found.fall;
      }
      zoom = zoom_on_pulse(r.file, analysis, r, rise, fall);
      c.zoom = &*zoom;
    }
    if (k == PlotKind::lattice && !analysis.sensors_log.empty() && c.trajectory.empty()) {
      c.trajectory = load_trajectory(analysis.sensors_log, spec->evidence);
      c.trajectory_source = analysis.sensors_log;
    }
    const std::string path = plot_path(out, k, req.kinds.size() > 1, r.file, several_files, several_signals ? r.signal : "");
    render_plot(k, c, path);
    written.push_back(path);
  }
  return written;
}

}  // namespace servoscope
