#include "output_file.hpp"

#include <filesystem>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <stdexcept>

namespace servoscope::cli {

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_ == "-") {
    f_ = std::tmpfile();
    if (!f_) throw std::runtime_error(fmt::format("cannot buffer standard output: {}", std::strerror(errno)));
    return;
  }
  // Not a regular file — /dev/null, a FIFO, a terminal: written as it is.
  // A temporary renamed over it would replace the device with a file (and
  // as root it can: `-o /dev/null` once left the machine without one).
  struct stat st{};
  if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw std::runtime_error(fmt::format("{}: error: cannot write: it is a directory", path_));
    f_ = std::fopen(path_.c_str(), "w");
    if (!f_) throw std::runtime_error(fmt::format("{}: error: cannot write: {}", path_, std::strerror(errno)));
    direct_ = true;
    return;
  }
  // A symbolic link keeps pointing where it did: the file it names is replaced.
  std::error_code ec;
  if (std::filesystem::is_symlink(path_, ec)) {
    const auto real = std::filesystem::canonical(path_, ec);
    if (!ec) target_ = real.string();
  }
  if (target_.empty()) target_ = path_;
  tmp_ = target_ + ".tmp-XXXXXX";
  int fd = ::mkstemp(tmp_.data());
  if (fd < 0) throw std::runtime_error(fmt::format("{}: error: cannot write: {}", path_, std::strerror(errno)));
  // mkstemp makes the file 0600; a report should get the usual permissions.
  mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  f_ = ::fdopen(fd, "w");
}

OutputFile::OutputFile(OutputFile&& o) noexcept
    : path_(std::move(o.path_)), target_(std::move(o.target_)), tmp_(std::move(o.tmp_)), f_(o.f_), direct_(o.direct_) {
  o.f_ = nullptr;
}

OutputFile& OutputFile::operator=(OutputFile&& o) noexcept {
  if (this != &o) {
    discard();
    path_ = std::move(o.path_);
    target_ = std::move(o.target_);
    tmp_ = std::move(o.tmp_);
    f_ = o.f_;
    direct_ = o.direct_;
    o.f_ = nullptr;
  }
  return *this;
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() {
  if (!f_) return;
  std::fclose(f_);
  f_ = nullptr;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void OutputFile::write(const std::string& s) { std::fwrite(s.data(), 1, s.size(), f_); }

void OutputFile::commit() {
  if (!f_) return;
  if (is_stdout()) {
    std::fflush(f_);
    std::rewind(f_);
    char buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f_)) > 0) std::fwrite(buf, 1, n, stdout);
    std::fflush(stdout);
    std::fclose(f_);
    f_ = nullptr;
    return;
  }
  bool ok = std::fflush(f_) == 0 && std::ferror(f_) == 0;
  ok = (std::fclose(f_) == 0) && ok;
  f_ = nullptr;
  if (direct_) {
    if (!ok) throw std::runtime_error(fmt::format("{}: error: cannot write: {}", path_, std::strerror(errno)));
    return;
  }
  if (!ok || std::rename(tmp_.c_str(), target_.c_str()) != 0) {
    std::string why = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw std::runtime_error(fmt::format("{}: error: cannot write: {}", path_, why));
  }
}

void check_plot_directory(const std::string& plot_path) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(plot_path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || ::access(dir.c_str(), W_OK) != 0)
    throw std::runtime_error(plot_path + ": error: cannot write: " +
                             (fs::is_directory(dir, ec) ? "the directory is not writable" : "no such directory"));
}

}  // namespace servoscope::cli
