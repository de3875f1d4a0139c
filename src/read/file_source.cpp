// Reading a capture file: one pass, fixed-size chunks, never the whole file.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <memory>
#include <vector>

#include "servoscope/read/formats.hpp"

namespace servoscope {
namespace {

constexpr std::size_t kChunk = 1u << 20;

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void os_error(const std::string& file, const char* what) {
  throw InputError({file, 0, 0}, fmt::format("{}: {}", what, std::strerror(errno)));
}

std::size_t read_some(int fd, char* buf, std::size_t n, const std::string& file) {
  while (true) {
    ssize_t r = ::read(fd, buf, n);
    if (r >= 0) return static_cast<std::size_t>(r);
    if (errno != EINTR) os_error(file, "cannot read");
  }
}

}  // namespace

std::string read_capture(const std::string& file, std::string_view format, CaptureSink& sink, Warnings& warnings,
                         const AnalogOptions& analog) {
  Fd f;
  f.fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) os_error(file, "cannot open");
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) os_error(file, "cannot stat");
  if (S_ISDIR(st.st_mode)) throw InputError({file, 0, 0}, "is a directory, not a capture file");
  ::posix_fadvise(f.fd, 0, 0, POSIX_FADV_SEQUENTIAL);

  std::vector<char> buf(kChunk);
  std::size_t n = read_some(f.fd, buf.data(), buf.size(), file);
  std::string fmt_id = format.empty() ? detect_format(file, std::string_view(buf.data(), n)) : std::string(format);
  auto reader = make_reader(fmt_id, file, sink, warnings, analog);
  while (n > 0) {
    reader->feed(std::string_view(buf.data(), n));
    if (reader->done()) return fmt_id;
    n = read_some(f.fd, buf.data(), buf.size(), file);
  }
  reader->finish();
  return fmt_id;
}

}  // namespace servoscope
