// Plots of a checked capture, drawn by gnuplot (through gnuplot-iostream):
//   timeline   pulse width against time: the spec's band and tolerance
//              shaded, the angle on a second axis, each state's window as a
//              coloured band with its number, every violation marked with its
//              rule, end-angle dwells drawn as spans
//   histogram  pulse widths, per state when states are known, each state's
//              window shaded
//   period     period against time, and its jitter about the nominal
//   lattice    the Para-analyzer's 12 regions of the (μ, λ) unit square for
//              the spec's control values, and a sensor log's trajectory
//   zoom       one pulse of a scope capture: the samples, state levels, the
//              reference with its hysteresis band, the interpolated crossings
//   horn       with a [servo] table: the commanded angle and the horn model's
//              angle against time, the stops, the stretches pressing on one
// The output's extension picks the terminal: .svg, .png or .pdf. gnuplot
// runs as a child process writing that file; nothing is printed.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_PLOT
#include "servoscope/base/stage.hpp"
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/plot/plot_data.hpp"

namespace servoscope {

enum class PlotKind { timeline, histogram, period, lattice, zoom, horn, path };
inline constexpr PlotKind kPlotKinds[] = {PlotKind::timeline, PlotKind::histogram, PlotKind::period, PlotKind::lattice,
                                          PlotKind::zoom, PlotKind::horn, PlotKind::path};
std::string_view plot_kind_name(PlotKind k);
std::optional<PlotKind> parse_plot_kind(std::string_view name);

// gnuplot missing, or failing to draw.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlotContext {
  const FileResult* result = nullptr;      // timeline, histogram, period, zoom
  const PlotRecorder* recorder = nullptr;  // timeline, histogram, period
  const Spec* spec = nullptr;              // bands, limits, states; the lattice's control values
  const PulseZoom* zoom = nullptr;         // zoom
  // lattice: the control values and chain (the spec's, unless set), and a
  // sensor log's (μ, λ) per mille in time order
  std::optional<pa_control> control;
  std::optional<para::Chain> chain;
  std::vector<std::pair<int, int>> trajectory;
  std::string trajectory_source;
};

// The gnuplot to run: $SERVOSCOPE_GNUPLOT, else `gnuplot` on PATH. Throws
// PlotError naming the Debian package when there is none.
std::string find_gnuplot();

// Draws `kind` into `out` (.svg, .png or .pdf). Throws PlotError.
void render_plot(PlotKind kind, const PlotContext& c, const std::string& out);

}  // namespace servoscope
