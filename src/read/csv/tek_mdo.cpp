// Tektronix MDO/MSO/DPO3000-4000, TBS1000C: a block of "key,value" lines
// (Model, Firmware Version, Sample Interval, Zero Index…) then a
// TIME,CH1,CH2… row and the data. The time is rebuilt from the Sample
// Interval and the Zero Index when both are given, else read from the first
// row; digital blocks' own TIME columns are skipped (the first one is used).
// Detected: "Model" or "Firmware Version" first.
#include <fmt/format.h>
#include <cmath>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_tek_mdo(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "tek-mdo";
  double interval = 0, zero = 0;
  bool has_zero = false;
  for (std::size_t i = 0; i < head.size(); ++i) {
    auto f = split(head[i].text, ',');
    double v = 0;
    if (f[0] == "Sample Interval" && f.size() > 1 && number(f[1], v)) interval = v;
    if (f[0] == "Zero Index" && f.size() > 1 && number(f[1], v)) zero = v, has_zero = true;
    if (f[0] == "Horizontal Units" && f.size() > 1 && f[1] == "Hz") fail(file, head[i].line, "a frequency record (Horizontal Units Hz), not a time record");
    if (istarts_with(f[0], "TIME")) {
      // TIME,CH1,CH2 (digital blocks may bring TIME columns of their own: the first one is used)
      L.has_time_col = true;
      L.time_col = 0;
      for (std::size_t c = 1; c < f.size(); ++c)
        if (!f[c].empty() && !istarts_with(f[c], "TIME")) L.channels.push_back({std::string(f[c]), c, 1.0});
      L.first_data = i + 1;
      if (interval > 0) {
        L.uniform = true;
        L.dt = femtos_from_seconds(interval);
        if (has_zero) L.t0 = samples_to_femtos(-zero, L.dt);
        else L.t0_from_first_row = true;
      }
      return L;
    }
  }
  fail(file, head.back().line, "Tektronix header without the TIME,CH… row");
}

bool detect_tek_mdo(const HeadView& h) { return h.first_field == "Model" || h.first_field == "Firmware Version"; }

}  // namespace servoscope::csv
