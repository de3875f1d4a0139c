// The command line's side of the plots: the --kind/--plot-kind list.
#pragma once
#include <string>
#include <vector>

#include "servoscope/plot/file_plots.hpp"

namespace servoscope::cli {

// "timeline,zoom" → the kinds; throws a usage error naming `option`.
std::vector<PlotKind> parse_plot_kinds(const std::string& text, const char* option);

}  // namespace servoscope::cli
