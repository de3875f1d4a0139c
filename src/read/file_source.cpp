// Reading a capture: one pass, fixed-size chunks, never the whole file.
#include <fcntl.h>
#include <poll.h>
#include <csignal>
#include <chrono>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <memory>
#include <optional>

#include "servoscope/read/formats.hpp"
#include "servoscope/read/pieces.hpp"
#include "servoscope/read/sigrok_session.hpp"

namespace servoscope {
namespace {

constexpr std::size_t kChunk = 1u << 20;

std::atomic<const std::atomic<int>*> g_stop{nullptr};

// Throws Interrupted when the stop flag is set.
void check_stop(std::uint64_t bytes) {
  const std::atomic<int>* f = g_stop.load(std::memory_order_relaxed);
  if (f && f->load(std::memory_order_relaxed)) throw Interrupted(stop_reason(f->load()), bytes);
}
// What format detection looks at: the header of every format fits in it
// (a VCD's first `$` or a CSV's header rows), and pipes may deliver less.
constexpr std::size_t kDetectHead = 64u << 10;

[[noreturn]] void os_error(const std::string& file, const char* what) {
  throw InputError({file, 0, 0}, fmt::format("{}: {}", what, std::strerror(errno)));
}

class FileSource : public ByteSource {
 public:
  // (the buffer is not zeroed: a vector's 1 MiB of zeros was a fault per
  // 4 KiB page and 2–3 ms for every file, a 3000-row export too; and a
  // file smaller than a chunk gets a buffer its size: under the sanitizers
  // a 1 MiB buffer's shadow memory cost each small capture more than its
  // reading, a fifth of the sr fuzz harness's time. A live stream's file,
  // which may grow, keeps the whole chunk.)
  explicit FileSource(const std::string& file, bool may_grow = false) : file_(file) {
    if (file == "-") {  // standard input: a pipe from a logic analyser, or a file redirected
      fd_ = STDIN_FILENO;
      owned_ = false;
      buf_ = std::make_unique_for_overwrite<char[]>(cap_);
      return;
    }
    fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) os_error(file, "cannot open");
    struct stat st {};
    if (::fstat(fd_, &st) != 0) os_error(file, "cannot stat");
    if (S_ISDIR(st.st_mode)) {
      ::close(fd_);
      throw InputError({file, 0, 0}, "is a directory, not a capture file");
    }
    ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
    if (!may_grow && S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) < kChunk)
      cap_ = std::max<std::size_t>(4096, static_cast<std::size_t>(st.st_size) + 1);
    buf_ = std::make_unique_for_overwrite<char[]>(cap_);
  }
  ~FileSource() override {
    if (owned_) ::close(fd_);
  }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;

  std::string_view next() override {
    while (true) {
      check_stop(given_);
      ssize_t r = ::read(fd_, buf_.get(), cap_);
      // Ctrl-C reaches the whole pipeline: the writer's end closes as the
      // signal comes, and an end of input then is no end of the capture
      if (r == 0) check_stop(given_);
      if (r >= 0) {
        given_ += static_cast<std::uint64_t>(r);
        return {buf_.get(), static_cast<std::size_t>(r)};
      }
      if (errno != EINTR) os_error(file_, "cannot read");
    }
  }
  std::uint64_t given() const override { return given_; }

 protected:
  std::uint64_t given_ = 0;
  int fd() const { return fd_; }
  char* buffer() { return buf_.get(); }
  const std::string& name() const { return file_; }

 private:
  std::string file_;
  std::size_t cap_ = kChunk;
  std::unique_ptr<char[]> buf_;
  int fd_ = -1;
  bool owned_ = true;
};

// A stream with no end: waits in poll() a tick at a time, so that the stop
// flag, the duration and the status line are seen however quiet the stream.
class LiveSource final : public FileSource {
 public:
  LiveSource(const std::string& file, LiveOptions o)
      : FileSource(file, true), o_(std::move(o)), start_(std::chrono::steady_clock::now()), last_tick_(start_) {
    struct stat st {};
    regular_ = ::fstat(fd(), &st) == 0 && S_ISREG(st.st_mode);
  }

  std::string_view next() override {
    while (true) {
      check_stop(given_);
      const auto now = std::chrono::steady_clock::now();
      if (o_.duration_s > 0 && std::chrono::duration<double>(now - start_).count() >= o_.duration_s)
        throw Interrupted("--duration", given_);
      if (o_.on_tick && std::chrono::duration<double>(now - last_tick_).count() >= o_.tick_s) {
        last_tick_ = now;
        o_.on_tick();
      }
      pollfd p{fd(), POLLIN, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(o_.tick_s * 1000));
      if (ready < 0 && errno != EINTR) os_error(name(), "cannot wait for input");
      if (ready <= 0) continue;
      const ssize_t r = ::read(fd(), buffer(), kChunk);
      if (r < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        os_error(name(), "cannot read");
      }
      if (r == 0) {
        check_stop(given_);  // (closed by the same Ctrl-C: a stop, not the end)
        if (!(o_.follow && regular_)) return {};  // a pipe's writer has closed it: the end
        ::poll(nullptr, 0, static_cast<int>(o_.tick_s * 1000));  // tail -f: wait for more
        continue;
      }
      given_ += static_cast<std::uint64_t>(r);
      return {buffer(), static_cast<std::size_t>(r)};
    }
  }

 private:
  LiveOptions o_;
  std::chrono::steady_clock::time_point start_, last_tick_;
  bool regular_ = false;
};

// A chunk already taken from a source, handed out again before the rest.
class PrefixedSource : public ByteSource {
 public:
  PrefixedSource(std::string_view first, ByteSource& rest) : first_(first), rest_(rest) {}
  std::string_view next() override {
    if (!given_) {
      given_ = true;
      if (!first_.empty()) return first_;
    }
    return rest_.next();
  }

 private:
  std::string_view first_;
  ByteSource& rest_;
  bool given_ = false;
};

// A regular file read at offsets, for the pieces driver.
class FileAccess final : public RandomAccess {
 public:
  FileAccess(std::string file, int fd, std::uint64_t size) : file_(std::move(file)), fd_(fd), size_(size) {}
  ~FileAccess() override { ::close(fd_); }
  FileAccess(const FileAccess&) = delete;
  FileAccess& operator=(const FileAccess&) = delete;
  std::uint64_t size() const override { return size_; }
  std::size_t read_at(char* to, std::size_t n, std::uint64_t offset) const override {
    std::size_t got = 0;
    while (got < n && offset + got < size_) {
      const ssize_t r = ::pread(fd_, to + got, n - got, static_cast<off_t>(offset + got));
      if (r == 0) break;  // the file shrank while read
      if (r < 0) {
        if (errno == EINTR) continue;
        os_error(file_, "cannot read");
      }
      got += static_cast<std::size_t>(r);
    }
    return got;
  }

 private:
  std::string file_;
  int fd_;
  std::uint64_t size_;
};

// The file as a RandomAccess when it is a regular file of at least
// `min_bytes`; else none (it is read as a stream).
std::unique_ptr<FileAccess> open_for_pieces(const std::string& file, std::uint64_t min_bytes) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return nullptr;  // the stream's open says why
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || static_cast<std::uint64_t>(st.st_size) < min_bytes) {
    ::close(fd);
    return nullptr;
  }
  return std::make_unique<FileAccess>(file, fd, static_cast<std::uint64_t>(st.st_size));
}

}  // namespace

std::unique_ptr<ByteSource> open_file_source(const std::string& file) { return std::make_unique<FileSource>(file); }

std::unique_ptr<ByteSource> open_live_source(const std::string& file, LiveOptions options) {
  return std::make_unique<LiveSource>(file, std::move(options));
}

void set_stop_flag(const std::atomic<int>* flag) { g_stop.store(flag); }

std::string stop_reason(int value) {
  return value == SIGTERM ? "SIGTERM" : value == SIGINT ? "SIGINT" : fmt::format("signal {}", value);
}

void check_read_stop(std::uint64_t bytes) { check_stop(bytes); }

std::string_view MemorySource::next() {
  std::size_t n = bytes_.size();
  if (chunk_size_) n = std::min(n, std::max<std::size_t>(1, chunk_size_()));
  std::string_view chunk = bytes_.substr(0, n);
  bytes_.remove_prefix(n);
  return chunk;
}

namespace {
// A format a stream cannot be: one that needs the whole file.
void refuse_unstreamable_head(const std::string& file, std::string_view head, std::string_view format) {
  if (is_zip(head) || format == "sigrok-session")
    throw InputError({file, 0, 0}, "a sigrok session (.sr) is a zip, read whole once it is written: `servoscope check` "
                                   "it when the capture ends, or stream sigrok-cli as VCD (-O vcd) into watch");
  if (format == "saleae-binary")
    throw InputError({file, 0, 0}, "a Saleae binary export is read whole once it is written: `servoscope check` it "
                                   "when the capture ends, or stream a CSV or VCD export into watch");
}

// The reader of `format`, or of the format `head` shows ("": detect it),
// and that format's id: the one step every way of reading a capture takes.
// `live`: a stream, which a format that needs the whole file cannot be.
struct Chosen {
  std::string format;
  std::unique_ptr<Reader> reader;
};
Chosen choose_reader(const std::string& file, std::string_view head, std::string_view format, CaptureSink& sink,
                     Warnings& warnings, const AnalogOptions& analog, bool live = false) {
  if (live) refuse_unstreamable_head(file, head, format);  // a zip before detection, which knows none
  Chosen c{format.empty() ? detect_format(file, head) : std::string(format), nullptr};
  if (live) refuse_unstreamable_head(file, head, c.format);
  c.reader = make_reader(c.format, file, sink, warnings, analog);
  return c;
}

// Enough of a live stream's head to know its format by.
bool head_complete(std::string_view head) {
  if (head.find("$enddefinitions") != std::string_view::npos) return true;
  return static_cast<std::size_t>(std::count(head.begin(), head.end(), '\n')) >= 64;
}

}  // namespace

std::string read_capture(ByteSource& source, const std::string& file, std::string_view format, CaptureSink& sink,
                         Warnings& warnings, const AnalogOptions& analog, bool live) {
  std::string_view chunk = source.next();
  std::string head;  // only when the first chunk is too short to detect from
  if (format.empty() && !chunk.empty() && chunk.size() < kDetectHead && !(live && head_complete(chunk))) {
    head.assign(chunk);
    std::optional<Interrupted> stopped;  // a stop while the head came in: what came is still read
    while (head.size() < kDetectHead && !(live && head_complete(head))) {
      try {
        chunk = source.next();
      } catch (const Interrupted& e) {
        stopped = e;
        break;
      }
      if (chunk.empty()) break;
      head.append(chunk);
    }
    if (stopped) {
      choose_reader(file, head, format, sink, warnings, analog, live).reader->feed(head);
      throw *stopped;
    }
  }
  const std::string_view first = head.empty() ? chunk : std::string_view(head);
  auto [fmt_id, reader] = choose_reader(file, first, format, sink, warnings, analog, live);
  if (!head.empty()) {
    reader->feed(head);
    if (reader->done()) return fmt_id;
    if (chunk.empty()) {  // the head was all there is
      reader->finish();
      return fmt_id;
    }
    chunk = source.next();
  }
  while (!chunk.empty()) {
    reader->feed(chunk);
    if (reader->done()) return fmt_id;
    chunk = source.next();
  }
  reader->finish();
  return fmt_id;
}

namespace {
// Passes chunks through, telling `progress` of each.
class CountingSource : public ByteSource {
 public:
  CountingSource(std::unique_ptr<ByteSource> inner, ReadProgress& progress) : inner_(std::move(inner)), progress_(progress) {}
  std::string_view next() override {
    const std::string_view chunk = inner_->next();
    if (!chunk.empty()) progress_.on_read(chunk.size());
    return chunk;
  }

 private:
  std::unique_ptr<ByteSource> inner_;
  ReadProgress& progress_;
};
}  // namespace

std::string read_capture(const std::string& file, std::string_view format, CaptureSink& sink, Warnings& warnings,
                         const AnalogOptions& analog, ReadProgress* progress, const PieceOptions& pieces) {
  // a big regular file on several threads, where its reader can be cut
  if (file != "-" && pieces.jobs != 1 && format != "sigrok-session")
    if (auto in = open_for_pieces(file, pieces.min_bytes)) {
      std::string head(kDetectHead, '\0');
      head.resize(in->read_at(head.data(), head.size(), 0));
      if (!is_zip(head)) {
        auto [fmt_id, reader] = choose_reader(file, head, format, sink, warnings, analog);
        read_in_pieces(*in, 0, *reader, pieces, progress);
        return fmt_id;
      }
    }
  std::unique_ptr<ByteSource> source = open_file_source(file);
  if (progress) source = std::make_unique<CountingSource>(std::move(source), *progress);
  // a zip (a sigrok session) is read by libzip from the file, not as a stream
  if (file != "-" && (format == "sigrok-session" || format.empty())) {
    std::string_view first = source->next();
    if (format == "sigrok-session" || is_zip(first)) {
      source.reset();
      read_sigrok_session(file, sink, warnings, analog);
      return "sigrok-session";
    }
    // not a zip: the rest as any capture, its first chunk first
    PrefixedSource rest(first, *source);
    return read_capture(rest, file, format, sink, warnings, analog);
  }
  return read_capture(*source, capture_name(file), format, sink, warnings, analog);
}

void refuse_unstreamable(const std::string& file, std::string_view format) {
  auto in = open_for_pieces(file, 0);
  if (!in) return;  // not a regular file: the stream's own read says what it is
  std::string head(kDetectHead, '\0');
  head.resize(in->read_at(head.data(), head.size(), 0));
  refuse_unstreamable_head(file, head, format);
  if (format.empty() && !is_zip(head)) refuse_unstreamable_head(file, head, detect_format(file, head));
}

}  // namespace servoscope
