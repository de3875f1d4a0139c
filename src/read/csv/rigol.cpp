// Rigol DS1000Z/MSO1000Z/DS2000 ("X,CH1,Start,Increment," then
// "Sequence,Volt,start,inc"), DS1000E ("Time,X(CH1)" with a unit row) and
// MSO5000 "save memory" ("CH1(V),t0 = -25s, tInc = 2e-06s,"). The time is
// rebuilt from Start/t0 and Increment except on the DS1000E, which writes it.
#include <fmt/format.h>
#include <algorithm>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_rigol(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "rigol";
  auto f0 = split(head[0].text, ',');
  if (f0[0].starts_with("Time") && f0.size() > 1 && f0[1].starts_with("X(")) {  // DS1000E
    std::string name(f0[1].substr(2, f0[1].size() - 3));
    L.has_time_col = true;
    L.channels.push_back({name, 1, 1.0});
    L.first_data = 2;
    return L;
  }
  if (f0[0].find("t0 =") == std::string_view::npos && head[0].text.find("t0 =") != std::string_view::npos) {
    // MSO5000 "save memory": CH1(V),t0 = -25s, tInc = 2e-06s,
    double t0 = 0, inc = 0;
    for (auto& f : f0) {
      auto eq = f.find('=');
      if (eq == std::string_view::npos) continue;
      std::string_view key = trim(f.substr(0, eq)), val = trim(f.substr(eq + 1));
      if (!val.empty() && val.back() == 's') val.remove_suffix(1);
      if (key == "t0") number(val, t0);
      if (key == "tInc") number(val, inc);
    }
    if (!(inc > 0)) fail(file, head[0].line, "Rigol header without tInc");
    L.uniform = true;
    L.t0 = femtos_from_seconds(t0);
    L.dt = femtos_from_seconds(inc);
    std::string name(f0[0].substr(0, f0[0].find('(')));
    L.channels.push_back({name, 0, 1.0});
    L.first_data = 1;
    return L;
  }
  // X,CH1,Start,Increment,  /  Sequence,Volt,start,inc   (or CH1,CH2,Start,Increment, / Volt,Volt,start,inc)
  auto start_col = std::find(f0.begin(), f0.end(), "Start");
  if (start_col == f0.end() || start_col + 1 == f0.end() || *(start_col + 1) != "Increment")
    fail(file, head[0].line, "Rigol header without Start,Increment");
  const std::size_t sc = static_cast<std::size_t>(start_col - f0.begin());
  if (head.size() < 2) fail(file, head[0].line, "Rigol header ends after one line");
  auto f1 = split(head[1].text, ',');
  double start = 0, inc = 0;
  if (f1.size() <= sc + 1 || !number(f1[sc], start) || !number(f1[sc + 1], inc) || !(inc > 0))
    fail(file, head[1].line, "Rigol header: Start and Increment are not numbers");
  L.uniform = true;
  L.t0 = femtos_from_seconds(start);
  L.dt = femtos_from_seconds(inc);
  for (std::size_t c = 0; c < sc; ++c)
    if (f0[c] != "X") L.channels.push_back({std::string(f0[c]), c, 1.0});
  L.first_data = 2;
  return L;
}

bool detect_rigol(const HeadView& h) {
  return h.l0.find("Start,Increment") != std::string_view::npos || h.l0.find(",X(CH") != std::string_view::npos ||
         h.l0.find("t0 =") != std::string_view::npos;
}

}  // namespace servoscope::csv
