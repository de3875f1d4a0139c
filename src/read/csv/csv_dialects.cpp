// The header of each instrument's CSV export, as it writes it (see
// ../shared/reference/capture-formats.md for the layouts quoted here).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "csv_layout.hpp"
#include "servoscope/base/units.hpp"
#include "servoscope/read/csv_reader.hpp"

namespace servoscope {
namespace csv {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  while (true) {
    auto p = line.find(sep);
    out.push_back(trim(line.substr(0, p)));
    if (p == std::string_view::npos) break;
    line.remove_prefix(p + 1);
  }
  return out;
}

bool parse_number(std::string_view s, bool decimal_comma, double& out) {
  Decimal d;
  if (parse_decimal(s, decimal_comma ? ',' : '.', d) && d.mantissa < (1ull << 53) && d.exp10 >= -22 && d.exp10 <= 22) {
    // exact mantissa and power of ten: one correctly rounded operation
    static constexpr double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const double m = static_cast<double>(d.mantissa);
    out = d.exp10 >= 0 ? m * p10[d.exp10] : m / p10[-d.exp10];
    if (d.negative) out = -out;
    return true;
  }
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  if (decimal_comma) {
    char buf[64];
    if (s.size() >= sizeof buf) return false;
    std::memcpy(buf, s.data(), s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      if (buf[i] == ',') buf[i] = '.';
    auto r = std::from_chars(buf, buf + s.size(), out);
    return r.ec == std::errc() && r.ptr == buf + s.size();
  }
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool is_number(std::string_view s) {
  double v;
  return parse_number(s, false, v);
}

namespace {

bool number(std::string_view s, double& v) { return parse_number(s, false, v); }
bool starts_with_ci(std::string_view s, std::string_view p) {
  if (s.size() < p.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) != std::tolower(static_cast<unsigned char>(p[i]))) return false;
  return true;
}

[[noreturn]] void fail(const std::string& file, std::uint32_t line, const std::string& msg) {
  throw InputError({file, line, 0}, msg);
}

// Seconds per unit of a time or volts per unit of a value: "(ms)", "us",
// "µs" (U+00B5 or U+03BC), "(mV)"...; 0 when unknown.
double unit_scale(std::string_view u, char base) {
  u = trim(u);
  if (u.size() >= 2 && (u.front() == '(' || u.front() == '[')) u = u.substr(1, u.size() - 2);
  u = trim(u);
  // µ (either code point) as u
  std::string s;
  for (std::string_view micro : {"\xC2\xB5", "\xCE\xBC"})
    if (u.starts_with(micro)) {
      s.push_back('u');
      u.remove_prefix(micro.size());
      break;
    }
  s.append(u.data(), u.size());
  if (s.empty()) return 0;
  const char last = static_cast<char>(std::tolower(static_cast<unsigned char>(s.back())));
  const std::string lower = [&] {
    std::string l = s;
    for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  }();
  if (base == 's') {
    const auto fs = time_unit_femtos(s);
    return fs ? static_cast<double>(*fs) / 1e15 : 0;
  }
  if (last != 'v') return 0;
  if (lower == "v" || lower == "volt" || lower == "volts") return 1;
  if (s.size() == 2) {
    switch (s[0]) {
      case 'm': return 1e-3;
      case 'u': return 1e-6;
      case 'k': return 1e3;
      case 'n': return 1e-9;
    }
  }
  return 0;
}

}  // namespace

// "time_ms", "Time (us)", "t [s]", "time": seconds per unit, or 0 if not a time name.
double time_name_scale(std::string_view name) {
  std::string l(trim(name));
  for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!(l.starts_with("time") || l == "t" || l.starts_with("t_") || l.starts_with("t ") || l.starts_with("t[") ||
        l.starts_with("t(")))
    return 0;
  auto cut = l.find_first_of("_([ ");
  if (cut == std::string::npos) return 1;
  double s = unit_scale(std::string_view(l).substr(cut + 1), 's');
  return s > 0 ? s : 1;
}

namespace {

// ---- Tektronix TDS1000/TDS2000/TBS1000 -------------------------------------
Layout tek_tds(const std::string& file, const std::vector<HeadLine>& head) {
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
  L.t0 = -static_cast<Femtos>(std::llround(trigger * static_cast<double>(L.dt)));
  L.channels.push_back({sources[0].empty() ? "CH1" : sources[0], 4, 1.0});
  if (two) L.channels.push_back({sources[1].empty() ? "CH2" : sources[1], 10, 1.0});
  L.first_data = 0;  // data start on the first row, beside the header
  return L;
}

// ---- Tektronix MDO/MSO/DPO/TBS1000C ------------------------------------------
Layout tek_mdo(const std::string& file, const std::vector<HeadLine>& head) {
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
    if (starts_with_ci(f[0], "TIME")) {
      // TIME,CH1,CH2 (digital blocks may bring TIME columns of their own: the first one is used)
      L.has_time_col = true;
      L.time_col = 0;
      for (std::size_t c = 1; c < f.size(); ++c)
        if (!f[c].empty() && !starts_with_ci(f[c], "TIME")) L.channels.push_back({std::string(f[c]), c, 1.0});
      L.first_data = i + 1;
      if (interval > 0) {
        L.uniform = true;
        L.dt = femtos_from_seconds(interval);
        if (has_zero) L.t0 = -static_cast<Femtos>(std::llround(zero * static_cast<double>(L.dt)));
        else L.t0_from_first_row = true;
      }
      return L;
    }
  }
  fail(file, head.back().line, "Tektronix header without the TIME,CH… row");
}

// ---- Rigol ------------------------------------------------------------------
Layout rigol(const std::string& file, const std::vector<HeadLine>& head) {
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

// ---- Siglent ------------------------------------------------------------------
Layout siglent(const std::string& file, const std::vector<HeadLine>& head) {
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
    if (starts_with_ci(f[0], "Second")) {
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

// ---- Keysight/Agilent InfiniiVision ----------------------------------------------
Layout keysight(const std::string& file, const std::vector<HeadLine>& head) {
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

// ---- PicoScope -------------------------------------------------------------------
Layout picoscope(const std::string& file, const std::vector<HeadLine>& head) {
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

// ---- logic analysers -------------------------------------------------------------
Layout saleae(const std::string&, const std::vector<HeadLine>& head) {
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

// "1 MHz", "250 kHz", "24000000" → Hz
double rate_of(std::string_view s) {
  s = trim(s);
  std::size_t n = 0;
  while (n < s.size() && (std::isdigit(static_cast<unsigned char>(s[n])) || s[n] == '.')) ++n;
  double v = 0;
  if (!number(s.substr(0, n), v)) return 0;
  std::string_view u = trim(s.substr(n));
  if (u.starts_with("GHz")) return v * 1e9;
  if (u.starts_with("MHz")) return v * 1e6;
  if (u.starts_with("kHz")) return v * 1e3;
  return v;
}

Layout sigrok_or_dsview(const std::string& file, const std::vector<HeadLine>& head, bool dsview) {
  Layout L;
  L.dialect = dsview ? "dsview" : "sigrok";
  L.digital = true;
  double rate = 0;
  std::size_t i = 0;
  for (; i < head.size() && head[i].text.starts_with(";"); ++i) {
    auto t = head[i].text;
    for (std::string_view key : {"Samplerate:", "Sample rate:"})
      if (auto p = t.find(key); p != std::string_view::npos) rate = rate_of(t.substr(p + key.size()));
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
    for (std::size_t c = 0; c < f.size(); ++c)
      if (!f[c].empty() || !names) L.channels.push_back({names ? std::string(f[c]) : fmt::format("D{}", c), c, 1.0});
  }
  L.first_data = names ? i + 1 : i;
  return L;
}

Layout generic(const std::string& file, const std::vector<HeadLine>& head, char sep, const char* name) {
  Layout L;
  L.dialect = name;
  L.sep = sep;
  auto f0 = split(head[0].text, sep);
  L.time_scale = time_name_scale(f0[0]);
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

Layout parse_header(const std::string& dialect, const std::string& file, const std::vector<HeadLine>& head) {
  if (head.empty()) throw InputError({file, 0, 0}, "empty file: nothing to read");
  Layout L;
  if (dialect == "tek-tds") L = tek_tds(file, head);
  else if (dialect == "tek-mdo") L = tek_mdo(file, head);
  else if (dialect == "rigol") L = rigol(file, head);
  else if (dialect == "siglent") L = siglent(file, head);
  else if (dialect == "keysight") L = keysight(file, head);
  else if (dialect == "picoscope") L = picoscope(file, head);
  else if (dialect == "saleae") L = saleae(file, head);
  else if (dialect == "sigrok") L = sigrok_or_dsview(file, head, false);
  else if (dialect == "dsview") L = sigrok_or_dsview(file, head, true);
  else if (dialect == "ltspice") L = generic(file, head, '\t', "ltspice");
  else L = generic(file, head, head[0].text.find(';') != std::string_view::npos && head[0].text.find(',') == std::string_view::npos ? ';' : ',', "generic");
  if (L.channels.empty()) throw InputError({file, head[0].line, 0}, "no channel columns in the header");
  return L;
}

}  // namespace csv

const std::vector<std::string_view>& csv_dialects() {
  static const std::vector<std::string_view> d{"tek-tds", "tek-mdo", "rigol",  "siglent", "keysight", "picoscope",
                                               "saleae",  "sigrok",  "dsview", "generic", "ltspice"};
  return d;
}

std::string detect_csv_dialect(std::string_view head) {
  using csv::split;
  using csv::trim;
  if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);
  std::vector<std::string_view> lines;
  while (!head.empty() && lines.size() < 40) {
    auto nl = head.find('\n');
    if (nl == std::string_view::npos) break;  // only whole lines
    std::string_view l = head.substr(0, nl);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back(l);
    head.remove_prefix(nl + 1);
  }
  if (lines.empty()) return "";
  const std::string_view l0 = lines[0];
  auto first_field = trim(split(l0, ',')[0]);
  if (first_field == "Record Length") {
    auto f = split(l0, ',');
    if (f.size() >= 5 && csv::is_number(f[3]) && csv::is_number(f[4])) return "tek-tds";
    if (f.size() >= 2 && f[1].starts_with("Analog:")) return "siglent";
  }
  if (first_field == "Model" || first_field == "Firmware Version") return "tek-mdo";
  for (auto& l : lines)
    if (l.starts_with("Sample Interval,CH") || l.starts_with("Record Length,Analog")) return "siglent";
  if (first_field == "Source") return "siglent";
  if (first_field == "x-axis") return "keysight";
  if (l0.find("Start,Increment") != std::string_view::npos || l0.find(",X(CH") != std::string_view::npos ||
      l0.find("t0 =") != std::string_view::npos)
    return "rigol";
  if (l0.starts_with(";")) {
    for (auto& l : lines)
      if (l.find("Sample rate:") != std::string_view::npos) return "dsview";
    return "sigrok";
  }
  if (l0.starts_with("Time [s]") || l0.starts_with("Time[s]")) return "saleae";
  if (lines.size() >= 2 && trim(lines[1]).starts_with("(")) return "picoscope";
  if (l0.find('\t') != std::string_view::npos && l0.find(',') == std::string_view::npos) return "ltspice";
  // generic: a header row of names with a time column first, then numbers
  const char sep = l0.find(',') != std::string_view::npos ? ',' : ';';
  auto f = split(l0, sep);
  if (f.size() >= 2 && !csv::is_number(f[0]) && csv::time_name_scale(f[0]) > 0) return "generic";
  return "";
}

}  // namespace servoscope
