// Digilent WaveForms (Analog Discovery, Electronics Explorer, ADP…), File →
// Export of the Oscilloscope or the Logic Analyzer, as .csv (commas) or .txt
// (tabs): "#Digilent WaveForms Oscilloscope Acquisition" (or "Logic Analyzer
// Acquisition"), more "#Key: value" lines (Device Name, Serial Number, Date
// Time, Sample rate, Samples, Trigger, one line a channel), perhaps an empty
// line, then "Time (s),Channel 1 (V),Channel 2 (V)" — or "Time (s)\tDIO 0\t…"
// for the logic analyser, whose values are 0/1 (X before the trigger's data)
// — and a row a sample.
#include "dialect.hpp"
#include "servoscope/base/units.hpp"

namespace servoscope::csv {

Layout parse_digilent(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "digilent";
  L.digital = head[0].text.find("Logic Analyzer") != std::string_view::npos;
  std::size_t i = 0;
  for (; i < head.size() && (head[i].text.empty() || head[i].text.starts_with("#")); ++i) {
    // "#Sample rate: 2e+06Hz": the time column prints as many digits as it
    // likes (-2.4999515), so the interval comes from here
    const std::string_view key = "#Sample rate:";
    if (!head[i].text.starts_with(key)) continue;
    if (auto hz = parse_frequency(head[i].text.substr(key.size())); hz && *hz < 1e15)
      L.resolution = femtos_from_seconds(1 / *hz);
  }
  if (i == head.size()) fail(file, head.back().line, "no column names after the # lines");
  L.sep = head[i].text.find('\t') != std::string_view::npos ? '\t' : ',';
  const auto f = split(head[i].text, L.sep);
  const double ts = time_name_scale(f[0]);
  if (!(ts > 0)) fail(file, head[i].line, "the first column is not the time (\"Time (s)\")");
  L.has_time_col = true;
  L.time_scale = ts;
  for (std::size_t c = 1; c < f.size(); ++c) {
    if (f[c].empty()) continue;
    std::string_view name = f[c];
    double scale = 1.0;
    // "Channel 1 (V)", "Math 1 (mV)": the unit in brackets
    if (auto lb = name.rfind(" ("); lb != std::string_view::npos && name.back() == ')') {
      const double v = unit_scale(name.substr(lb + 2, name.size() - lb - 3), 'v');
      if (v > 0) scale = v;
      name = trim(name.substr(0, lb));
    }
    L.channels.push_back({std::string(name), c, scale});
  }
  L.first_data = i + 1;
  return L;
}

bool detect_digilent(const HeadView& h) { return h.l0.starts_with("#Digilent WaveForms"); }

}  // namespace servoscope::csv
