#include "servoscope/base/diagnostic.hpp"

#include <fmt/format.h>

namespace servoscope {

std::string format_location(const Location& at) {
  if (at.line == 0) return at.file;
  if (at.col == 0) return fmt::format("{}:{}", at.file, at.line);
  return fmt::format("{}:{}:{}", at.file, at.line, at.col);
}

InputError::InputError(Location at, const std::string& message)
    : std::runtime_error(fmt::format("{}: error: {}", format_location(at), message)),
      at_(std::move(at)),
      message_(message) {}

std::string Warning::to_string() const { return fmt::format("{}: warning: {}", format_location(at), message); }

void Warnings::add(Location at, std::string message) {
  if (list_.size() >= kMax) {
    ++dropped_;
    return;
  }
  list_.push_back({std::move(at), std::move(message)});
}

}  // namespace servoscope
