#include "plots.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>

namespace servoscope::cli {

namespace fs = std::filesystem;

std::vector<PlotKind> parse_plot_kinds(const std::string& text, const char* option) {
  std::vector<PlotKind> kinds;
  std::string_view rest = text;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view name = rest.substr(0, comma);
    auto k = parse_plot_kind(name);
    if (!k) throw CLI::ValidationError(option, fmt::format("'{}' is not a plot: timeline, histogram, period, lattice or zoom", name));
    kinds.push_back(*k);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (kinds.empty()) throw CLI::ValidationError(option, "name at least one plot");
  return kinds;
}

}  // namespace servoscope::cli
