// Text from other people's files — file names, signal names, headers — made
// safe for the formats that require UTF-8 (XML, HTML, SVG, JSON), and
// compared the way people write it (ASCII case ignored).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <string>
#include <string_view>

namespace servoscope {

// `s` with every byte that starts no valid UTF-8 sequence (Latin-1, a cut
// multi-byte character, an overlong form, a surrogate) replaced by U+FFFD.
std::string valid_utf8(std::string_view s);

// ASCII letters compared without case ("CH2" = "ch2"); other bytes exactly.
bool iequals(std::string_view a, std::string_view b);
bool istarts_with(std::string_view s, std::string_view prefix);

}  // namespace servoscope
