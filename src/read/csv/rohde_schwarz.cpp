// Rohde & Schwarz RTB/RTM/RTA/RTC and the Hameg HMO series they grew from:
// the waveform CSV the scope writes to its USB stick (user manuals, "Waveform
// file formats"): a first line of units and names — "in s,CH1 in V" (RTC1000,
// HMO) or "[s],CH1[V]" (RTM20xx, RTB2000) — then "time,value" rows in
// scientific notation, the time relative to the trigger. Peak-detect records
// give each time twice (the interval's minimum and maximum). An FFT export
// ("in Hz,FFT in dBm") is no time record and is refused.
#include "dialect.hpp"

namespace servoscope::csv {
namespace {

// "CH1 in V" → CH1, "V"; "CH2[mV]" → CH2, "mV"; "D0" → D0, ""
std::pair<std::string_view, std::string_view> name_and_unit(std::string_view f) {
  if (auto p = f.find(" in "); p != std::string_view::npos) return {trim(f.substr(0, p)), trim(f.substr(p + 4))};
  if (f.starts_with("in ")) return {"", trim(f.substr(3))};
  if (auto lb = f.find('['); lb != std::string_view::npos && f.back() == ']')
    return {trim(f.substr(0, lb)), f.substr(lb + 1, f.size() - lb - 2)};
  return {f, ""};
}

}  // namespace

Layout parse_rohde_schwarz(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "rohde-schwarz";
  const auto f0 = split(head[0].text, ',');
  const auto [tname, tunit] = name_and_unit(f0[0]);
  if (tunit == "Hz") fail(file, head[0].line, "an FFT export (in Hz), not a time record: save the waveform, not the spectrum");
  const double ts = unit_scale(tunit, 's');
  if (!(ts > 0)) fail(file, head[0].line, "the first column's unit is not a time");
  L.has_time_col = true;
  L.time_scale = ts;
  for (std::size_t c = 1; c < f0.size(); ++c) {
    const auto [name, unit] = name_and_unit(f0[c]);
    if (name.empty()) continue;
    const double v = unit.empty() ? 1.0 : unit_scale(unit, 'v');
    L.channels.push_back({std::string(name), c, v > 0 ? v : 1.0});
  }
  L.first_data = 1;
  return L;
}

bool detect_rohde_schwarz(const HeadView& h) {
  return (h.first_field == "in s" || h.first_field == "[s]" || h.first_field == "in Hz" || h.first_field == "[Hz]") &&
         h.l0.find(',') != std::string_view::npos;
}

}  // namespace servoscope::csv
