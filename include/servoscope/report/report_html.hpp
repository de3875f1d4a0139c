// A one-file HTML report: the verdict, per-file and per-state tables, the
// violations with their times and source lines, and the plots as inline SVG
// (no scripts, no network). Each figure's ids are prefixed so that several
// gnuplot SVGs live in one page.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_REPORT
#include "servoscope/base/stage.hpp"
#include <ostream>
#include <string>
#include <vector>

#include <memory>

#include "servoscope/check/serial_check.hpp"
#include "servoscope/plot/file_plots.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope {

struct HtmlFigure {
  std::string caption;
  std::string svg;   // a gnuplot SVG file's text
  std::string kind;  // "timeline": said instead of the caption once the page has said it
};

// `figures[i]` belong to `outcomes[i]`; `shared` (e.g. the lattice) come after
// the files. At most `max_violations` violations of each rule and file are
// listed, in time order.
void write_html_report(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec,
                       const std::vector<std::vector<HtmlFigure>>& figures, const std::vector<HtmlFigure>& shared,
                       std::size_t max_violations = 100);

// The whole page for `check --html`: each file's plots drawn by gnuplot as
// SVG into a private temporary directory (removed after) and inlined, the
// lattice once at the end when the spec has states. `recorders[i]` and the
// analysis options are those that checked `outcomes[i]`. Throws PlotError.
std::string html_report_page(const std::vector<FileOutcome>& outcomes, const Spec& spec,
                             const std::vector<std::unique_ptr<PlotRecorder>>& recorders, const AnalysisOptions& a);

// A Dynamixel bus's page: the verdict, the spec, each capture's report and
// its goal-position plot (`svgs[i]`: a gnuplot SVG file's text, "" for none).
void write_serial_html(std::ostream& out, const std::vector<SerialResult>& results, const Spec& spec,
                       const std::vector<std::string>& svgs);

}  // namespace servoscope
