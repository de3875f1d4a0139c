// sigrok-cli's CSV output and DSView's export: ";" comment lines (the
// sample rate among them), then a row of names (or numbers straight away),
// one row per sample. A time column is used when there is one, else the
// time is rebuilt from the sample rate. DSView writes "Sample rate:".
// libsigrok 0.5 writes the channel names only in a comment,
// "; Channels (6/16): /PWM_U_HIGH, /PWM_U_LOW, …", and a row of channel
// types ("logic,logic,…") where the names would be: the comment's names are
// the channels'.
#include <fmt/format.h>

#include <algorithm>

#include "dialect.hpp"

namespace servoscope::csv {

namespace {

Layout sigrok_or_dsview(const std::string& file, const std::vector<HeadLine>& head, bool dsview) {
  Layout L;
  L.dialect = dsview ? "dsview" : "sigrok";
  L.digital = true;
  double rate = 0;
  std::vector<std::string_view> named;  // from "; Channels (n/m): a, b, …"
  std::size_t i = 0;
  for (; i < head.size() && head[i].text.starts_with(";"); ++i) {
    auto t = head[i].text;
    for (std::string_view key : {"Samplerate:", "Sample rate:"})
      if (auto p = t.find(key); p != std::string_view::npos) rate = rate_of(t.substr(p + key.size()));
    if (auto p = t.find("Channels ("); p != std::string_view::npos)
      if (auto c = t.find("):", p); c != std::string_view::npos) {
        named.clear();
        std::string_view rest = t.substr(c + 2);
        while (!rest.empty()) {
          const auto comma = rest.find(',');
          std::string_view name = rest.substr(0, comma);
          while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
          while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
          named.push_back(name);
          rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
        }
      }
  }
  if (i == head.size()) fail(file, head.back().line, "no data after the ; comment lines");
  auto f = split(head[i].text, ',');
  const bool names = !is_number(f[0]);
  const double ts = names ? time_name_scale(f[0]) : 0;
  if (ts > 0) {
    L.has_time_col = true;
    L.time_scale = ts;
    for (std::size_t c = 1; c < f.size(); ++c)
      if (!f[c].empty()) L.channels.push_back({std::string(f[c]), c, 1.0});
  } else {
    if (!(rate > 0)) fail(file, head[i].line, "no time column and no Samplerate in the header");
    L.uniform = true;
    L.dt = femtos_from_seconds(1.0 / rate);
    // a row of channel types where the names would be: the comment names them
    const bool types = names && std::all_of(f.begin(), f.end(), [](std::string_view x) { return x == "logic" || x == "analog"; });
    const bool from_comment = (types || !names) && named.size() == f.size();
    for (std::size_t c = 0; c < f.size(); ++c)
      if (!f[c].empty() || !names)
        L.channels.push_back({from_comment ? std::string(named[c]) : names ? std::string(f[c]) : fmt::format("D{}", c), c, 1.0});
  }
  L.first_data = names ? i + 1 : i;
  return L;
}

}  // namespace

Layout parse_sigrok(const std::string& file, const std::vector<HeadLine>& head) {
  return sigrok_or_dsview(file, head, false);
}

Layout parse_dsview(const std::string& file, const std::vector<HeadLine>& head) {
  return sigrok_or_dsview(file, head, true);
}

bool detect_dsview(const HeadView& h) {
  if (!h.l0.starts_with(";")) return false;
  for (auto& l : h.lines)
    if (l.find("Sample rate:") != std::string_view::npos) return true;
  return false;
}

bool detect_sigrok(const HeadView& h) { return h.l0.starts_with(";"); }

}  // namespace servoscope::csv
