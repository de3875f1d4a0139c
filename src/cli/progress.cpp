#include "progress.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace servoscope::cli {
namespace {

std::string bytes_text(double b) {
  if (b >= 1e9) return fmt::format("{:.2f} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.0f} MB", b / 1e6);
  return fmt::format("{:.0f} kB", b / 1e3);
}

}  // namespace

TerminalProgress::TerminalProgress(const std::vector<std::string>& files) {
  for (const auto& f : files) {
    struct stat st{};
    if (f == "-" || ::stat(f.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
      total_ = 0;
      break;
    }
    total_ += static_cast<std::uint64_t>(st.st_size);
  }
  start_ = last_ = std::chrono::steady_clock::now();
  // SERVOSCOPE_PROGRESS_AFTER=SECONDS: when the line first appears (tests use 0)
  if (const char* a = std::getenv("SERVOSCOPE_PROGRESS_AFTER")) after_ = std::chrono::duration<double>(std::atof(a));
}

TerminalProgress::~TerminalProgress() {
  if (shown_) std::fputs("\r\033[K", stderr);
}

std::unique_ptr<TerminalProgress> TerminalProgress::make(const std::vector<std::string>& files, bool quiet) {
  if (quiet || !::isatty(STDERR_FILENO)) return nullptr;
  for (const char* ci : {"CI", "GITHUB_ACTIONS", "GITLAB_CI"})
    if (const char* v = std::getenv(ci); v && *v) return nullptr;
  return std::make_unique<TerminalProgress>(files);
}

void TerminalProgress::on_read(std::size_t bytes) {
  done_ += bytes;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < after_) return;
  std::unique_lock lock(m_, std::try_to_lock);  // another thread drawing: this chunk is counted, not drawn
  if (!lock.owns_lock() || (shown_ && now - last_ < std::chrono::milliseconds(200))) return;
  draw(now);
}

void TerminalProgress::draw(std::chrono::steady_clock::time_point now) {
  last_ = now;
  shown_ = true;
  const double done = static_cast<double>(done_.load());
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double rate = secs > 0 ? done / secs : 0;
  std::string line = total_ ? fmt::format("servoscope: {} of {} read ({:.0f} %)", bytes_text(done), bytes_text(static_cast<double>(total_)),
                                          100 * std::min(1.0, done / static_cast<double>(total_)))
                            : fmt::format("servoscope: {} read", bytes_text(done));
  if (rate > 0) line += fmt::format(", {}/s", bytes_text(rate));
  // a second pass (the chip's pin re-judged) reads past the total: no estimate then
  if (total_ && rate > 0 && done < static_cast<double>(total_))
    line += fmt::format(", {:.0f} s left", (static_cast<double>(total_) - done) / rate);
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
}

}  // namespace servoscope::cli
