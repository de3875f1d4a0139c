// servoscope(1) and the bash completion, from the command line's definition.
#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <string_view>

namespace servoscope::cli {

std::string man_page(const CLI::App& app, std::string_view version);
std::string bash_completion(const CLI::App& app);

}  // namespace servoscope::cli
