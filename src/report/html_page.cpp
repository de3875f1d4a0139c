#include <fmt/format.h>
#include <stdlib.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "servoscope/read/sensor_log.hpp"
#include "servoscope/report/report_html.hpp"

namespace servoscope {

// The HTML report: each file's plots drawn as SVG into a scratch directory
// and inlined, the lattice once at the end when the spec has states.
std::string html_report_page(const std::vector<FileOutcome>& outcomes, const Spec& spec,
                             const std::vector<std::unique_ptr<PlotRecorder>>& recorders, const AnalysisOptions& a) {
  namespace fs = std::filesystem;
  std::string tmpl = (fs::temp_directory_path() / "servoscope-html-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a temporary directory for the plots");
  const fs::path dir = tmpl;
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};
  auto read = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::array<std::pair<PlotKind, const char*>, 6> per_file{
      {{PlotKind::timeline, "Pulse width against time: the spec's band (green) and tolerance (yellow), state windows, violations."},
       {PlotKind::histogram, "Pulse widths, per state when states are known, with each state's window."},
       {PlotKind::period, "Frame period and its jitter about the nominal."},
       {PlotKind::zoom, "One pulse as sampled: state levels, the 50 % reference with its hysteresis band, the crossings."},
       {PlotKind::horn, "The commanded angle and the horn's angle as the horn model predicts it (a model, not a measurement): "
                        "the mechanical stops dashed, the stretches pressing on a stop (stall) shaded red."},
       {PlotKind::path, "The robot's track among the world's walls, coloured by the Para-analyzer state in force, the footprint "
                        "drawn red where it touched a wall (the track a scripts/corridor run predicts, not a measurement)."}}};
  std::vector<std::vector<HtmlFigure>> figures(outcomes.size());
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (!outcomes[i].result) continue;
    PlotRequest req;
    for (auto& [k, caption] : per_file) {
      if (!plot_applies(k, *outcomes[i].result, &outcomes[i].spec_or(spec))) continue;
      req.kinds = {k};
      for (const auto& p : draw_plots(req, *outcomes[i].result, *recorders[i], &outcomes[i].spec_or(spec), a, (dir / fmt::format("f{}.svg", i)).string(), false))
        figures[i].push_back({caption, read(p), std::string(plot_kind_name(k))});
    }
  }
  std::vector<HtmlFigure> shared;
  if (!spec.states.empty()) {
    PlotContext c;
    c.spec = &spec;
    if (!a.sensors_log.empty()) {
      c.trajectory = load_trajectory(a.sensors_log, spec.evidence);
      c.trajectory_source = a.sensors_log;
    }
    const std::string p = (dir / "lattice.svg").string();
    render_plot(PlotKind::lattice, c, p);
    shared.push_back({"The Para-analyzer's lattice for the spec's control values" +
                          std::string(c.trajectory.empty() ? "." : ", with the sensor log's (μ, λ) trajectory."),
                      read(p), "lattice"});
  }
  std::ostringstream page;
  write_html_report(page, outcomes, spec, figures, shared);
  return page.str();
}

}  // namespace servoscope
