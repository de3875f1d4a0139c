// Keysight/Agilent InfiniiVision: "x-axis,1,2…" then "second,Volt,Volt…"
// and the data, the time in its own column. Units come from the second row.
#include <fmt/format.h>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_keysight(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "keysight";
  auto f0 = split(head[0].text, ',');
  if (head.size() < 2) fail(file, head[0].line, "Keysight header ends after one line");
  auto f1 = split(head[1].text, ',');
  L.has_time_col = true;
  L.time_scale = unit_scale(f1[0], 's') > 0 ? unit_scale(f1[0], 's') : 1.0;
  for (std::size_t c = 1; c < f0.size(); ++c)
    if (!f0[c].empty())
      L.channels.push_back({std::string(f0[c]), c,
                            c < f1.size() && unit_scale(f1[c], 'v') > 0 ? unit_scale(f1[c], 'v') : 1.0});
  L.first_data = 2;
  return L;
}

bool detect_keysight(const HeadView& h) { return h.first_field == "x-axis"; }

}  // namespace servoscope::csv
