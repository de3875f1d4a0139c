// The registry of CSV dialects: detection order, header parsing, the list
// `servoscope formats` shows. The layouts are quoted in
// ../shared/reference/capture-formats.md.
#include "dialect.hpp"
#include "servoscope/read/csv_reader.hpp"

namespace servoscope {
namespace csv {

const std::vector<Dialect>& dialects() {
  // Order matters where two could claim a file: a Tektronix TDS header and a
  // Siglent one both start with "Record Length" (TDS has numbers beside it);
  // DSView's comments are sigrok's plus "Sample rate:"; generic takes what
  // is left when its first column is named as a time.
  static const std::vector<Dialect> d{
      {"tek-tds", detect_tek_tds, parse_tek_tds},       {"tek-mdo", detect_tek_mdo, parse_tek_mdo},
      {"siglent", detect_siglent, parse_siglent},       {"keysight", detect_keysight, parse_keysight},
      {"rigol", detect_rigol, parse_rigol},             {"dsview", detect_dsview, parse_dsview},
      {"sigrok", detect_sigrok, parse_sigrok},          {"saleae", detect_saleae, parse_saleae},
      {"picoscope", detect_picoscope, parse_picoscope}, {"rohde-schwarz", detect_rohde_schwarz, parse_rohde_schwarz},
      {"digilent", detect_digilent, parse_digilent},    {"ltspice", detect_ltspice, parse_ltspice},
      {"generic", detect_generic, parse_generic},
  };
  return d;
}

Layout parse_header(const std::string& dialect, const std::string& file, const std::vector<HeadLine>& head) {
  if (head.empty()) throw InputError({file, 0, 0}, "empty file: nothing to read");
  const Dialect* chosen = &dialects().back();  // generic, for a name no dialect has
  for (auto& d : dialects())
    if (d.name == dialect) chosen = &d;
  Layout L = chosen->parse(file, head);
  if (L.channels.empty()) throw InputError({file, head[0].line, 0}, "no channel columns in the header");
  return L;
}

}  // namespace csv

const std::vector<std::string_view>& csv_dialects() {
  // as `servoscope formats` lists them
  static const std::vector<std::string_view> d{"tek-tds", "tek-mdo", "rigol",  "siglent",       "keysight", "picoscope",
                                               "rohde-schwarz", "digilent", "saleae", "sigrok", "dsview", "generic",
                                               "ltspice"};
  return d;
}

std::string detect_csv_dialect(std::string_view head) {
  if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);
  csv::HeadView h;
  while (!head.empty() && h.lines.size() < 40) {
    auto nl = head.find('\n');
    if (nl == std::string_view::npos) break;  // only whole lines
    std::string_view l = head.substr(0, nl);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    h.lines.push_back(l);
    head.remove_prefix(nl + 1);
  }
  if (h.lines.empty()) return "";
  h.l0 = h.lines[0];
  h.first_field = csv::trim(csv::split(h.l0, ',')[0]);
  for (auto& d : csv::dialects())
    if (d.detect(h)) return std::string(d.name);
  return "";
}

}  // namespace servoscope
