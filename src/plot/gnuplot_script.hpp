// Internal to the plots: a gnuplot script with its inline data, and the
// pieces every plot kind draws with (colours, reduced series, axes).
#pragma once
#include <fmt/format.h>

#include <array>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "servoscope/plot/plot.hpp"

namespace servoscope::plotting {

// Twelve distinguishable state colours (ColorBrewer "Paired"); 0 = no state.
inline constexpr std::array<const char*, 13> kStateColour{"#bbbbbb", "#1f78b4", "#e31a1c", "#33a02c", "#ff7f00",
                                                          "#6a3d9a", "#b15928", "#a6cee3", "#fb9a99", "#b2df8a",
                                                          "#fdbf6f", "#cab2d6", "#d4b000"};
inline constexpr const char* kDataColour = "#1f4e9a";
inline constexpr const char* kViolationColour = "#d62728";

// A gnuplot double-quoted string (enhanced text is off, so only \ and " matter).
std::string q(std::string_view s);
// A string as a column of inline data ('-'): double-quoted, for data is not
// a command (no substitution); a '"' becomes a ' and line ends blanks.
std::string qdata(std::string_view s);
// The gnuplot terminal for the output's extension (.svg, .png, .pdf).
std::string terminal_for(const std::string& out, int w, int h);
// Where a bin sits on the time axis: its one point, or its middle.
double bin_time(const MinMaxSeries& s, std::size_t k, const MinMaxSeries::Bin& b, const Timescale& ts);
// A series' non-empty bins as rows of time, mean, min, max (× scale, less
// offset), with a blank row where empty bins interrupt the series, so that
// lines and envelopes do not bridge a lost signal.
std::vector<std::vector<double>> gapped_rows(const MinMaxSeries& s, const Timescale& ts, double scale, double offset);
inline double ms(Femtos f) { return static_cast<double>(f) / 1e12; }
std::string duration_text(double s);
// Four or five significant digits, for labels: "1.5 s", "2.503 ms".
std::string short_duration(double s);

// A gnuplot script: commands, and after each plot command the rows of its
// '-' files, each block ended by 'e'.
class Script {
 public:
  explicit Script(const std::string& out, int w, int h) : out_(out) {
    cmd_ << terminal_for(out, w, h) << "\nset termoption noenhanced\nset encoding utf8\nset output " << q(out) << "\n";
  }
  std::ostringstream& cmd() { return cmd_; }
  // Rows for the next plot command's next '-'.
  template <class Rows>
  void data(const Rows& rows) {
    std::ostringstream s;
    s.precision(10);
    for (const auto& r : rows) {
      if constexpr (requires { r.begin(); }) {
        for (const auto& v : r) s << v << ' ';
      } else {
        std::apply([&](const auto&... v) { ((s << v << ' '), ...); }, r);
      }
      s << '\n';
    }
    pending_.push_back(s.str());
  }
  // The plot command, then the data given for it.
  void plot(const std::string& command) {
    cmd_ << command << "\n";
    for (const auto& b : pending_) cmd_ << b << "e\n";
    pending_.clear();
  }
  void run();

 private:
  std::string out_;
  std::ostringstream cmd_;
  std::vector<std::string> pending_;
};

// A series' plot clause (its data queued): a point with its min–max a bin
// while there are few points; an envelope of the min–max per column and a
// line through the means once reduced.
std::string series_plot(Script& s, const MinMaxSeries& m, const Timescale& ts, double scale, double offset, const char* colour,
                        const std::string& title);
// The capture's span on the time axis (seconds).
std::string time_range(const FileResult& r);
// The y range of the width axis: the data and the spec's band with margins.
std::pair<double, double> width_range(const PlotRecorder& r, const Spec* spec);
bool is_width_rule(Rule r);

// The plot kinds, one file each.
void timeline(const PlotContext& c, const std::string& out);
void histogram(const PlotContext& c, const std::string& out);
void period(const PlotContext& c, const std::string& out);
void lattice(const PlotContext& c, const std::string& out);
void zoom(const PlotContext& c, const std::string& out);
void horn(const PlotContext& c, const std::string& out);
void path(const PlotContext& c, const std::string& out);

}  // namespace servoscope::plotting
