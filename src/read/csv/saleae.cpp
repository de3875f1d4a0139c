// Saleae Logic 1 and 2 digital exports: "Time [s],Channel 0,…", one row
// per change, 0/1 values.
#include <fmt/format.h>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_saleae(const std::string&, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "saleae";
  L.digital = true;
  auto f0 = split(head[0].text, ',');
  L.has_time_col = true;
  for (std::size_t c = 1; c < f0.size(); ++c)
    if (!f0[c].empty()) L.channels.push_back({std::string(f0[c]), c, 1.0});
  L.first_data = 1;
  return L;
}

bool detect_saleae(const HeadView& h) { return h.l0.starts_with("Time [s]") || h.l0.starts_with("Time[s]"); }

}  // namespace servoscope::csv
