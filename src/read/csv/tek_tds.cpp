// Tektronix TDS1000/TDS2000/TBS1000 (and the PC software's two-channel
// form): the header runs down columns 1–3 beside the first 18 rows of data,
// the time is rebuilt from Sample Interval and Trigger Point (columns 4 and
// 5 hold a time column too, but with 5 significant digits only).
// Detected: "Record Length" first, numbers in columns 4 and 5.
// Refused: FFT/MATH exports (Horizontal Units Hz).
#include <fmt/format.h>
#include <cmath>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_tek_tds(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "tek-tds";
  L.uniform = true;
  double interval = 0, trigger = 0;
  std::string units;
  const auto first = split(head[0].text, ',');
  const bool two = first.size() >= 11 && first[6] == "Record Length";  // PC software: CH1 then CH2
  std::vector<std::string> sources(two ? 2 : 1);
  for (auto& h : head) {
    auto f = split(h.text, ',');
    if (f.empty() || f[0].empty()) continue;
    double v = 0;
    if (f[0] == "Sample Interval" && f.size() > 1 && number(f[1], v)) interval = v;
    if (f[0] == "Trigger Point" && f.size() > 1 && number(f[1], v)) trigger = v;
    if (f[0] == "Horizontal Units" && f.size() > 1) units = std::string(f[1]);
    if (f[0] == "Source" && f.size() > 1) sources[0] = std::string(f[1]);
    if (two && f.size() > 7 && f[6] == "Source") sources[1] = std::string(f[7]);
  }
  if (units == "Hz")
    fail(file, 1, "this is an FFT/MATH export (Horizontal Units Hz), not a time record: save the channel's waveform instead");
  if (!(interval > 0)) fail(file, 2, "Tektronix header without a Sample Interval");
  L.dt = femtos_from_seconds(interval);
  L.t0 = samples_to_femtos(-trigger, L.dt);
  L.channels.push_back({sources[0].empty() ? "CH1" : sources[0], 4, 1.0});
  if (two) L.channels.push_back({sources[1].empty() ? "CH2" : sources[1], 10, 1.0});
  L.first_data = 0;  // data start on the first row, beside the header
  return L;
}

bool detect_tek_tds(const HeadView& h) {
  if (h.first_field != "Record Length") return false;
  auto f = split(h.l0, ',');
  return f.size() >= 5 && is_number(f[3]) && is_number(f[4]);
}

}  // namespace servoscope::csv
