// Internal to the CSV reader: one instrument dialect a file, as libsigrok
// keeps one input module a format. Each dialect has its own file with what
// it supports, how it is detected from the first lines, and how its header
// becomes a Layout; dialects.cpp lists them in the order they are tried.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "csv_layout.hpp"
#include "servoscope/base/text.hpp"  // iequals, istarts_with: how every dialect compares names

namespace servoscope::csv {

// The first lines of a file (up to 40 whole lines, BOM and CR removed), as
// detection sees them.
struct HeadView {
  std::vector<std::string_view> lines;
  std::string_view l0;           // the first line
  std::string_view first_field;  // its first comma-separated field, trimmed
};

struct Dialect {
  std::string_view name;  // as given to --format
  bool (*detect)(const HeadView&);
  Layout (*parse)(const std::string& file, const std::vector<HeadLine>& head);
};

// In the order they are tried: the first whose detect() says yes is the file's.
const std::vector<Dialect>& dialects();

// ---- pieces every dialect uses (fields.cpp) ----
bool number(std::string_view s, double& v);  // parse_number, decimal point
[[noreturn]] void fail(const std::string& file, std::uint32_t line, const std::string& msg);
// Seconds per unit of a time (base 's') or volts per unit of a value (base
// 'v'): "(ms)", "us", "µs" (U+00B5 or U+03BC), "(mV)"…; 0 when unknown.
double unit_scale(std::string_view u, char base);
double rate_of(std::string_view s);
// `samples` sample intervals of `dt`, rounded; saturated at ±INT64_MAX
// beyond 64 bits (the reader then refuses the record's start as too far).
Femtos samples_to_femtos(double samples, Femtos dt);  // "1 MHz", "250 kHz", "24000000" → Hz

// ---- the dialects, one file each ----
Layout parse_tek_tds(const std::string& file, const std::vector<HeadLine>& head);
bool detect_tek_tds(const HeadView& h);
Layout parse_tek_mdo(const std::string& file, const std::vector<HeadLine>& head);
bool detect_tek_mdo(const HeadView& h);
Layout parse_siglent(const std::string& file, const std::vector<HeadLine>& head);
bool detect_siglent(const HeadView& h);
Layout parse_keysight(const std::string& file, const std::vector<HeadLine>& head);
bool detect_keysight(const HeadView& h);
Layout parse_rigol(const std::string& file, const std::vector<HeadLine>& head);
bool detect_rigol(const HeadView& h);
Layout parse_dsview(const std::string& file, const std::vector<HeadLine>& head);
bool detect_dsview(const HeadView& h);
Layout parse_sigrok(const std::string& file, const std::vector<HeadLine>& head);
bool detect_sigrok(const HeadView& h);
Layout parse_saleae(const std::string& file, const std::vector<HeadLine>& head);
bool detect_saleae(const HeadView& h);
Layout parse_picoscope(const std::string& file, const std::vector<HeadLine>& head);
bool detect_picoscope(const HeadView& h);
Layout parse_ltspice(const std::string& file, const std::vector<HeadLine>& head);
bool detect_ltspice(const HeadView& h);
Layout parse_rohde_schwarz(const std::string& file, const std::vector<HeadLine>& head);
bool detect_rohde_schwarz(const HeadView& h);
Layout parse_digilent(const std::string& file, const std::vector<HeadLine>& head);
bool detect_digilent(const HeadView& h);
Layout parse_generic(const std::string& file, const std::vector<HeadLine>& head);
bool detect_generic(const HeadView& h);

}  // namespace servoscope::csv
