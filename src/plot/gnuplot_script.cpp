#include "gnuplot_script.hpp"

#include "servoscope/base/text.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gnuplot-iostream.h>

namespace servoscope::plotting {

namespace fs = std::filesystem;

// A gnuplot double-quoted string (enhanced text is off, so only \ and " matter).
std::string q(std::string_view s) {
  // single quotes: gnuplot expands neither backslashes nor `command` in
  // them, so a file name with backquotes, $(…) or quotes is only text; a
  // quote is doubled, and a line end (which would end the command) blanked
  std::string out = "'";
  for (char c : valid_utf8(s)) {
    if (c == '\'') out += '\'';
    out += c == '\n' || c == '\r' ? ' ' : c;
  }
  return out + "'";
}

std::string qdata(std::string_view s) {
  std::string out = "\"";
  for (char c : valid_utf8(s)) out += c == '"' ? '\'' : c == '\n' || c == '\r' ? ' ' : c;
  return out + "\"";
}

namespace {
// A word for /bin/sh: single-quoted, each ' as '\''.
std::string shell_word(std::string_view s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string terminal_for(const std::string& out, int w, int h) {
  const std::string ext = fs::path(out).extension().string();
  if (ext == ".svg") return fmt::format("set terminal svg size {},{} dynamic font 'DejaVu Sans,11' background rgb 'white'", w, h);
  if (ext == ".png") return fmt::format("set terminal pngcairo size {},{} font 'DejaVu Sans,10' background rgb 'white'", w, h);
  if (ext == ".pdf") return fmt::format("set terminal pdfcairo size {:.2f}in,{:.2f}in font 'DejaVu Sans,9'", w / 100.0, h / 100.0);
  throw PlotError(fmt::format("{}: a plot is written as .svg, .png or .pdf", out));
}

// Where a bin sits on the time axis: its one point, or its middle.
double bin_time(const MinMaxSeries& s, std::size_t k, const MinMaxSeries::Bin& b, const Timescale& ts) {
  if (b.n == 1) return ts.seconds(b.first);
  return ts.seconds(s.origin()) + (static_cast<double>(k) + 0.5) * ts.seconds_f(static_cast<double>(s.bin_width()));
}

// A series' non-empty bins as rows of time, mean, min, max (× scale, less
// offset), with a blank row where empty bins interrupt the series, so that
// lines and envelopes do not bridge a lost signal.
std::vector<std::vector<double>> gapped_rows(const MinMaxSeries& s, const Timescale& ts, double scale, double offset) {
  std::vector<std::vector<double>> rows;
  const auto& bins = s.bins();
  bool gap = false;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const auto& b = bins[k];
    if (b.n == 0) {
      gap = !rows.empty();
      continue;
    }
    if (gap) rows.emplace_back();
    gap = false;
    rows.push_back({bin_time(s, k, b, ts), (b.mean() - offset) * scale, (b.min - offset) * scale, (b.max - offset) * scale});
  }
  return rows;
}

std::string duration_text(double s) { return format_duration(s, 1e-9, 0); }
// Four or five significant digits, for labels: "1.5 s", "2.503 ms".
std::string short_duration(double s) { return format_duration(s, s * 1e-4, 0); }


void Script::run() {
  const std::string gnuplot = find_gnuplot();
  // gnuplot's messages go to a private file: mkstemp's, not a predictable name
  std::string tmpl = (fs::temp_directory_path() / "servoscope-gnuplot-XXXXXX").string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw PlotError("cannot make a temporary file for gnuplot's messages");
  ::close(fd);
  const fs::path err = tmpl;
  std::error_code ec;
  fs::remove(out_, ec);
  {
    // gnuplot-iostream owns the pipe to the child; closing it waits for gnuplot.
    // "|| true": gnuplot's own messages (in err) say what failed; its exit
    // status would only make gnuplot-iostream print a line of its own.
    Gnuplot gp(fmt::format("{} 2>{} || true", shell_word(gnuplot), shell_word(err.string())));
    gp << cmd_.str() << "unset output\nexit\n";
    gp.flush();
  }
  std::ifstream e(err);
  std::stringstream msg;
  msg << e.rdbuf();
  fs::remove(err, ec);
  // gnuplot reports errors as `"-" line N: …`; warnings say "warning".
  std::string failure;
  std::istringstream lines(msg.str());
  for (std::string l; std::getline(lines, l);)
    if (l.find(" line ") != std::string::npos && l.find("warning") == std::string::npos) failure += (failure.empty() ? "" : "; ") + l;
  if (!failure.empty() || !fs::exists(out_) || fs::file_size(out_) == 0) {
    fs::remove(out_, ec);
    throw PlotError(fmt::format("gnuplot did not draw {}{}{}", out_, failure.empty() ? "" : ": ", failure));
  }
}

// A series' plot clause (its data queued): a point with its min–max a bin
// while there are few points; an envelope of the min–max per column and a
// line through the means once reduced.
std::string series_plot(Script& s, const MinMaxSeries& m, const Timescale& ts, double scale, double offset, const char* colour,
                        const std::string& title) {
  if (m.count() == 0) return fmt::format("NaN with points lc rgb '{}' title {}", colour, q(title + ": none"));
  const bool reduced = std::any_of(m.bins().begin(), m.bins().end(), [](const auto& b) { return b.n > 1; });
  if (!reduced) {
    s.data(gapped_rows(m, ts, scale, offset));
    return fmt::format("'-' using 1:2:3:4 with yerrorbars lc rgb '{}' pt 7 ps 0.35 title {}", colour, q(title));
  }
  const auto rows = gapped_rows(m, ts, scale, offset);
  s.data(rows);
  s.data(rows);
  return fmt::format("'-' using 1:3:4 with filledcurves fc rgb '{0}' fs transparent solid 0.35 noborder title {1}, "
                     "'-' using 1:2 with lines lc rgb '{0}' title 'mean per column'",
                     colour, q(title + " (min–max per column)"));
}

// The capture's span on the time axis (seconds).
std::string time_range(const FileResult& r) {
  const double a = r.timescale.seconds(r.start), b = r.timescale.seconds(r.end);
  return b > a ? fmt::format("set xrange [{}:{}]\n", a, b) : fmt::format("set xrange [{}:{}]\n", a, a + 1);
}

// The y range of the width axis: the data and the spec's band with margins.
std::pair<double, double> width_range(const PlotRecorder& r, const Spec* spec) {
  double lo = 1e300, hi = -1e300;
  for (const auto& b : r.widths.bins())
    if (b.n) lo = std::min(lo, b.min * 1e3), hi = std::max(hi, b.max * 1e3);
  if (spec) {
    lo = std::min(lo, ms(spec->pulse_min - spec->tolerance));
    hi = std::max(hi, ms(spec->pulse_max + spec->tolerance));
  }
  if (!(hi > lo)) lo = 0, hi = 3;
  const double m = (hi - lo) * 0.12;
  return {std::max(0.0, lo - m), hi + m};
}

bool is_width_rule(Rule r) {
  return r == Rule::pulse_width || r == Rule::state_width || r == Rule::register_mismatch || r == Rule::para_state;
}

}  // namespace servoscope::plotting
