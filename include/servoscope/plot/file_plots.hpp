// The plots of one checked file, for `plot`, `check --plot` and the HTML
// report: which kinds fit it, where each goes, and the zoom's pulse (found by
// a second pass over the file when it is asked for by time).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_PLOT
#include "servoscope/base/stage.hpp"
#include <string>
#include <vector>

#include "servoscope/plot/plot.hpp"

namespace servoscope {

struct PlotRequest {
  std::vector<PlotKind> kinds;  // in order
  bool explicit_kinds = false;  // asked for by name: a kind that cannot be drawn is an error, not skipped
  Tick zoom_at = -1;            // the pulse rising at or after this tick; -1: the first violation's, else the first
  std::string zoom_at_text;     // as given, for messages
};

// `out` for one file and one kind, or `out` with "-FILESTEM" (several files),
// "-SIGNAL" (several signals of a file: `signal` given, made safe for a file
// name) and "-KIND" (several kinds) before its extension.
std::string plot_path(const std::string& out, PlotKind kind, bool several_kinds, const std::string& file,
                      bool several_files, const std::string& signal = "");

// Whether `kind` can be drawn for this file (zoom: a scope capture; lattice:
// a spec with [[state]]s).
bool plot_applies(PlotKind kind, const FileResult& r, const Spec* spec);

// Draws each kind of `req` for one file into plot_path(…); returns the paths
// written. `analysis` is how the file was analysed (the zoom reads it again).
std::vector<std::string> draw_plots(const PlotRequest& req, const FileResult& r, const PlotRecorder& rec, const Spec* spec,
                                    const AnalysisOptions& analysis, const std::string& out, bool several_files,
                                    bool several_signals = false);

// `servoscope diff --plot`: the width timelines of two runs on one time
// axis, the base's grey under the new run's, the spec's band behind.
void draw_width_overlay(const FileResult& base, const PlotRecorder& base_rec, const FileResult& now,
                        const PlotRecorder& now_rec, const Spec* spec, const std::string& out);

}  // namespace servoscope
