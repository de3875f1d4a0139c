// The generic layout — a header row of names with a time column first
// (time, time_ms, Time (us), t [s]…), then numbers — and LTspice's
// tab-separated export of the same shape.
#include <fmt/format.h>

#include "dialect.hpp"
#include "servoscope/base/units.hpp"

namespace servoscope::csv {

namespace {

Layout generic(const std::string& file, const std::vector<HeadLine>& head, char sep, const char* name) {
  Layout L;
  L.dialect = name;
  L.sep = sep;
  auto f0 = split(head[0].text, sep);
  L.time_scale = time_name_scale(f0[0]);
  if (L.time_scale < 0)
    fail(file, head[0].line,
         fmt::format("the time column '{}' names no unit servoscope knows: name it time_s, time_ms, time_us, "
                     "Time (ns)… (units: {})",
                     f0[0], kTimeUnits));
  if (!(L.time_scale > 0))
    fail(file, head[0].line, fmt::format("the first column '{}' is not a time column (time, time_ms, Time (us), …)", f0[0]));
  L.has_time_col = true;
  for (std::size_t c = 1; c < f0.size(); ++c)
    if (!f0[c].empty()) L.channels.push_back({std::string(f0[c]), c, 1.0});
  if (L.channels.empty()) fail(file, head[0].line, "no value column after the time column");
  L.first_data = 1;
  return L;
}

}  // namespace

Layout parse_ltspice(const std::string& file, const std::vector<HeadLine>& head) {
  return generic(file, head, '\t', "ltspice");
}

// "," unless the header row has ";" and no ","
Layout parse_generic(const std::string& file, const std::vector<HeadLine>& head) {
  const std::string_view l0 = head[0].text;
  const char sep = l0.find(';') != std::string_view::npos && l0.find(',') == std::string_view::npos ? ';' : ',';
  return generic(file, head, sep, "generic");
}

bool detect_ltspice(const HeadView& h) {
  return h.l0.find('\t') != std::string_view::npos && h.l0.find(',') == std::string_view::npos;
}

bool detect_generic(const HeadView& h) {
  const char sep = h.l0.find(',') != std::string_view::npos ? ',' : ';';
  auto f = split(h.l0, sep);
  return f.size() >= 2 && !is_number(f[0]) && time_name_scale(f[0]) != 0;
}

}  // namespace servoscope::csv
