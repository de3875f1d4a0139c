// Siglent SDS1000X-E/SDS2000X: "Record Length,Analog:…", "Sample
// Interval,CH1:…" and "Source" lines, then "Second,Volt,…" and the data.
// Value units come from that row ("Volt", "mV"); with a Sample Interval the
// time is rebuilt from it and the first row's time.
#include <fmt/format.h>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_siglent(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "siglent";
  double interval = 0;
  std::vector<std::string> sources;
  for (std::size_t i = 0; i < head.size(); ++i) {
    auto f = split(head[i].text, ',');
    if (f[0] == "Sample Interval" && f.size() > 1) {
      auto v = f[1];
      if (auto c = v.find(':'); c != std::string_view::npos) v = v.substr(c + 1);  // "CH1:0.000002"
      number(v, interval);
    }
    if (f[0] == "Source")
      for (std::size_t c = 1; c < f.size(); ++c)
        if (!f[c].empty()) sources.emplace_back(f[c]);
    if (istarts_with(f[0], "Second")) {
      L.has_time_col = true;
      for (std::size_t c = 1; c < f.size(); ++c)
        if (!f[c].empty())
          L.channels.push_back({c - 1 < sources.size() ? sources[c - 1] : fmt::format("CH{}", c), c,
                                unit_scale(f[c], 'v') > 0 ? unit_scale(f[c], 'v') : 1.0});
      L.first_data = i + 1;
      if (interval > 0) {
        L.uniform = true;
        L.dt = femtos_from_seconds(interval);
        L.t0_from_first_row = true;
      }
      return L;
    }
  }
  fail(file, head.back().line, "Siglent header without the Second,Volt row");
}

bool detect_siglent(const HeadView& h) {
  if (h.first_field == "Record Length") {
    auto f = split(h.l0, ',');
    if (f.size() >= 2 && f[1].starts_with("Analog:")) return true;
  }
  for (auto& l : h.lines)
    if (l.starts_with("Sample Interval,CH") || l.starts_with("Record Length,Analog")) return true;
  return h.first_field == "Source";
}

}  // namespace servoscope::csv
