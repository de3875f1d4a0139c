// PicoScope 6/7: "Time,Channel A,…" then a unit row "(ms),(V),…" (µ as
// U+00B5 or U+03BC, or "us"), in the locale's form: "," and a decimal point,
// or ";" and a decimal comma. Unknown units are refused, never guessed.
#include <fmt/format.h>

#include "dialect.hpp"

namespace servoscope::csv {

Layout parse_picoscope(const std::string& file, const std::vector<HeadLine>& head) {
  Layout L;
  L.dialect = "picoscope";
  L.sep = head[0].text.find(';') != std::string_view::npos ? ';' : ',';
  L.decimal_comma = L.sep == ';';
  auto f0 = split(head[0].text, L.sep);
  if (head.size() < 2) fail(file, head[0].line, "PicoScope header ends after one line");
  auto f1 = split(head[1].text, L.sep);
  L.has_time_col = true;
  L.time_scale = unit_scale(f1[0], 's');
  if (!(L.time_scale > 0)) fail(file, head[1].line, fmt::format("unknown time unit '{}'", f1[0]));
  for (std::size_t c = 1; c < f0.size(); ++c) {
    if (f0[c].empty()) continue;
    double s = c < f1.size() ? unit_scale(f1[c], 'v') : 0;
    if (!(s > 0)) fail(file, head[1].line, fmt::format("unknown unit '{}' for {}", c < f1.size() ? f1[c] : "", f0[c]));
    L.channels.push_back({std::string(f0[c]), c, s});
  }
  L.first_data = 2;
  return L;
}

bool detect_picoscope(const HeadView& h) { return h.lines.size() >= 2 && trim(h.lines[1]).starts_with("("); }

}  // namespace servoscope::csv
