// Internal to the reports: how every JSON report is dumped. File and signal
// names come from other people's files: bytes that are not UTF-8 become
// U+FFFD rather than stop the report.
#pragma once
#include <nlohmann/json.hpp>

namespace servoscope {

inline constexpr auto kInvalidUtf8 = nlohmann::json::error_handler_t::replace;

}  // namespace servoscope
