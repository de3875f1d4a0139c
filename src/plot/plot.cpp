#include "servoscope/plot/plot.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "gnuplot_script.hpp"

namespace servoscope {

namespace fs = std::filesystem;
namespace {
bool executable(const std::string& p) { return ::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p); }
}  // namespace

using namespace plotting;

std::string_view plot_kind_name(PlotKind k) {
  switch (k) {
    case PlotKind::timeline: return "timeline";
    case PlotKind::histogram: return "histogram";
    case PlotKind::period: return "period";
    case PlotKind::lattice: return "lattice";
    case PlotKind::zoom: return "zoom";
    case PlotKind::horn: return "horn";
    case PlotKind::path: return "path";
  }
  return "?";
}

std::optional<PlotKind> parse_plot_kind(std::string_view name) {
  for (PlotKind k : kPlotKinds)
    if (plot_kind_name(k) == name) return k;
  return std::nullopt;
}

std::string find_gnuplot() {
  if (const char* env = std::getenv("SERVOSCOPE_GNUPLOT"); env && *env) {
    if (executable(env)) return env;
    throw PlotError(fmt::format("SERVOSCOPE_GNUPLOT={} is not an executable; unset it or install the Debian package gnuplot-nox", env));
  }
  if (const char* path = std::getenv("PATH")) {
    std::string_view p = path;
    while (!p.empty()) {
      const auto colon = p.find(':');
      const std::string dir(p.substr(0, colon));
      const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
      if (executable(candidate)) return candidate;
      if (colon == std::string_view::npos) break;
      p.remove_prefix(colon + 1);
    }
  }
  throw PlotError("gnuplot is not installed: plots need it (Debian package gnuplot-nox: apt-get install gnuplot-nox)");
}

void render_plot(PlotKind kind, const PlotContext& c, const std::string& out) {
  const bool needs_capture = kind != PlotKind::lattice;
  if (needs_capture && (!c.result || (!c.recorder && kind != PlotKind::zoom)))
    throw PlotError(fmt::format("the {} plot needs a capture", plot_kind_name(kind)));
  switch (kind) {
    case PlotKind::timeline: return timeline(c, out);
    case PlotKind::histogram: return histogram(c, out);
    case PlotKind::period: return period(c, out);
    case PlotKind::lattice: return lattice(c, out);
    case PlotKind::zoom:
      if (!c.zoom) throw PlotError("the zoom plot needs a pulse of a scope capture");
      return zoom(c, out);
    case PlotKind::horn:
      if (!c.recorder->horn) throw PlotError("the horn plot needs a spec with a [servo] table");
      return horn(c, out);
    case PlotKind::path:
      if (!c.result->displacement || c.result->displacement->poses == 0)
        throw PlotError("the path plot needs a capture with the robot's track, checked with --world");
      return path(c, out);
  }
}

}  // namespace servoscope
