#include "servoscope/read/sigrok_session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "servoscope/base/units.hpp"
#include "zip_library.hpp"

namespace servoscope {
namespace {

constexpr std::uint64_t kFsPerTick = 1000;  // picoseconds, when a sample is no whole number of femtoseconds
constexpr std::uint64_t kPsPerSecond = 1'000'000'000'000;

constexpr std::size_t kMaxMetadata = 64u << 10;
constexpr std::uint32_t kMaxProbes = 4096;      // as the CSV reader's channels
constexpr std::size_t kChunk = 1u << 20;        // bytes read from an entry at a time
constexpr std::uint32_t kMaxChunks = 1u << 20;  // chunk files of one channel

[[noreturn]] void fail(const std::string& file, std::uint32_t line, const std::string& why) {
  throw InputError({file, line, 0}, why);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// "24 MHz", "200 kHz", "24000000" (base/units' parser): whole hertz, 0 if not
std::uint64_t rate_hz(std::string_view s) {
  const std::optional<double> hz = parse_frequency(s);
  if (!hz || *hz < 1 || *hz > 1e15 || std::fabs(*hz - std::round(*hz)) > 1e-6) return 0;
  return static_cast<std::uint64_t>(std::llround(*hz));
}

bool whole(std::string_view s, std::uint32_t& v) {
  s = trim(s);
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
}

// libzip (zip_library.hpp), loaded by the entry points at the end of this
// file before anything here calls it
const zip::Library& lz() { return zip::library({}); }

struct ZipCloser {
  void operator()(zip_t* z) const { lz().discard(z); }
};
struct FileCloser {
  void operator()(zip_file_t* f) const { lz().fclose(f); }
};

// One channel's samples, entry after entry of the archive, in blocks.
class EntryStream {
 public:
  EntryStream(zip_t* z, const std::string& file, std::vector<std::string> names)
      : z_(z), file_(file), names_(std::move(names)), buf_(std::make_unique_for_overwrite<char[]>(kChunk)) {}
  // The next bytes (a multiple of nothing in particular); empty at the end.
  std::string_view next() {
    while (true) {
      if (!f_) {
        if (entry_ == names_.size()) return {};
        f_.reset(lz().fopen(z_, names_[entry_].c_str(), 0));
        if (!f_) fail(file_, 0, fmt::format("the session's {} cannot be read: {}", names_[entry_], lz().strerror(z_)));
      }
      const zip_int64_t n = lz().fread(f_.get(), buf_.get(), kChunk);
      if (n < 0)
        fail(file_, 0, fmt::format("the session's {} is damaged: {}", names_[entry_], lz().file_strerror(f_.get())));
      if (n > 0) return {buf_.get(), static_cast<std::size_t>(n)};
      f_.reset();
      ++entry_;
    }
  }
  const std::string& current() const { return names_[std::min(entry_, names_.size() - 1)]; }

 private:
  zip_t* z_;
  const std::string& file_;
  std::vector<std::string> names_;
  std::size_t entry_ = 0;
  std::unique_ptr<zip_file_t, FileCloser> f_;
  // not zeroed: a vector's 1 MiB of zeros cost every channel's stream a
  // memset and its page faults (half of the sr fuzz harness's time)
  std::unique_ptr<char[]> buf_;
};

// Fixed-size samples from an EntryStream, across its block boundaries.
class Samples {
 public:
  Samples(EntryStream s, std::size_t size) : s_(std::move(s)), size_(size), carry_(size) {}
  // The next sample's bytes, or nullptr at the end.
  const unsigned char* next() {
    if (at_ + size_ <= block_.size()) {
      const auto* p = reinterpret_cast<const unsigned char*>(block_.data() + at_);
      at_ += size_;
      return p;
    }
    // a sample cut by the block's end: gather it
    std::size_t have = block_.size() - at_;
    if (have) std::memcpy(carry_.data(), block_.data() + at_, have);
    while (have < size_) {
      block_ = s_.next();
      at_ = 0;
      if (block_.empty()) {
        if (have > 0) cut_ = true;
        return nullptr;
      }
      const std::size_t take = std::min(size_ - have, block_.size());
      std::memcpy(carry_.data() + have, block_.data(), take);
      have += take;
      at_ = take;
    }
    return carry_.data();
  }
  bool cut() const { return cut_; }  // the data ended inside a sample
  const std::string& entry() const { return s_.current(); }

 private:
  EntryStream s_;
  std::size_t size_;
  std::string_view block_;
  std::size_t at_ = 0;
  std::vector<unsigned char> carry_;
  bool cut_ = false;
};

class SessionReader {
 public:
  SessionReader(zip_t* z, const std::string& file, CaptureSink& sink, Warnings& warnings, const AnalogOptions& analog)
      : z_(z), file_(file), sink_(sink), warnings_(warnings), analog_(analog) {}

  void read() {
    const std::string version = entry_text("version", 16);
    if (trim(version) != "1" && trim(version) != "2")
      fail(file_, 0, fmt::format("a sigrok session of version '{}': servoscope reads versions 1 and 2",
                                 printable(trim(version))));
    parse_metadata(entry_text("metadata", kMaxMetadata));
    header();
  }

 private:
  static std::string printable(std::string_view s) {
    std::string out;
    for (char c : s.substr(0, 40)) out += (c >= ' ' && c < 127) ? c : '?';
    return out;
  }

  std::string entry_text(const char* name, std::size_t limit) {
    zip_stat_t st;
    if (lz().stat(z_, name, 0, &st) != 0)
      fail(file_, 0, fmt::format("a zip archive without a '{}' entry: not a sigrok session (.sr)", name));
    if ((st.valid & ZIP_STAT_SIZE) && st.size > limit)
      fail(file_, 0, fmt::format("the session's {} is {} bytes, more than {}: not a sigrok session", name, st.size, limit));
    std::unique_ptr<zip_file_t, FileCloser> f(lz().fopen(z_, name, 0));
    if (!f) fail(file_, 0, fmt::format("the session's {} cannot be read: {}", name, lz().strerror(z_)));
    std::string text(limit + 1, '\0');
    zip_int64_t got = 0;
    while (static_cast<std::size_t>(got) < text.size()) {
      const zip_int64_t n = lz().fread(f.get(), text.data() + got, text.size() - static_cast<std::size_t>(got));
      if (n < 0) fail(file_, 0, fmt::format("the session's {} is damaged: {}", name, lz().file_strerror(f.get())));
      if (n == 0) break;
      got += n;
    }
    if (static_cast<std::size_t>(got) > limit) fail(file_, 0, fmt::format("the session's {} is too large", name));
    text.resize(static_cast<std::size_t>(got));
    return text;
  }

  // [device 1] of the INI metadata; other devices are said and skipped.
  void parse_metadata(const std::string& text) {
    std::string_view rest = text, section;
    std::uint32_t line = 0;
    bool other_device = false;
    while (!rest.empty()) {
      const auto nl = rest.find('\n');
      std::string_view l = trim(rest.substr(0, nl));
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
      ++line;
      if (l.empty() || l[0] == ';' || l[0] == '#') continue;
      if (l.front() == '[') {
        if (l.back() != ']') fail(file_, line, "metadata: a section header without its ']'");
        section = l.substr(1, l.size() - 2);
        if (section.starts_with("device ") && section != "device 1") other_device = true;
        continue;
      }
      const auto eq = l.find('=');
      if (eq == std::string_view::npos) fail(file_, line, fmt::format("metadata: '{}' is not KEY=VALUE", printable(l)));
      if (section != "device 1") continue;
      const std::string_view key = trim(l.substr(0, eq)), value = trim(l.substr(eq + 1));
      std::uint32_t n = 0;
      if (key == "capturefile") capturefile_ = value;
      else if (key == "samplerate") {
        rate_ = rate_hz(value);
        if (!rate_) fail(file_, line, fmt::format("metadata: samplerate '{}' is not a whole number of Hz", printable(value)));
      } else if (key == "unitsize") {
        if (!whole(value, unitsize_) || unitsize_ == 0 || unitsize_ > kMaxProbes / 8)
          fail(file_, line, fmt::format("metadata: unitsize '{}' is not 1 to {} bytes", printable(value), kMaxProbes / 8));
      } else if (key == "total probes") {
        if (!whole(value, total_probes_) || total_probes_ > kMaxProbes)
          fail(file_, line, fmt::format("metadata: total probes '{}' is not 0 to {}", printable(value), kMaxProbes));
      } else if (key.starts_with("probe") && whole(key.substr(5), n)) {
        if (n == 0 || n > kMaxProbes) fail(file_, line, fmt::format("metadata: {} is no probe 1 to {}", key, kMaxProbes));
        probes_[n] = {std::string(value), line};
      } else if (key.starts_with("analog") && whole(key.substr(6), n)) {
        if (n == 0 || n > 2 * kMaxProbes) fail(file_, line, fmt::format("metadata: {} is out of range", key));
        analogs_[n] = {std::string(value), line};
      }
    }
    if (other_device) warnings_.add({file_, 0, 0}, "the session holds more than one device: only [device 1] is read");
    if (!rate_) fail(file_, 0, "metadata: no samplerate in [device 1]");
    if (probes_.empty() && analogs_.empty()) fail(file_, 0, "metadata: no probeN or analogN channel in [device 1]");
    if (!probes_.empty()) {
      if (capturefile_.empty()) fail(file_, 0, "metadata: logic channels but no capturefile");
      if (unitsize_ == 0) fail(file_, 0, "metadata: logic channels but no unitsize");
      for (auto& [n, p] : probes_)
        if (n > unitsize_ * 8)
          fail(file_, p.second, fmt::format("metadata: probe{} lies beyond unitsize {} ({} bits a sample)", n, unitsize_,
                                            unitsize_ * 8));
    }
  }

  // The chunk files of one channel: NAME-1, NAME-2, … (or NAME alone).
  std::vector<std::string> chunks(const std::string& name) {
    std::vector<std::string> out;
    if (lz().name_locate(z_, name.c_str(), 0) >= 0) return {name};
    for (std::uint32_t k = 1; k <= kMaxChunks; ++k) {
      std::string n = fmt::format("{}-{}", name, k);
      if (lz().name_locate(z_, n.c_str(), 0) < 0) break;
      out.push_back(std::move(n));
    }
    if (out.empty()) fail(file_, 0, fmt::format("the session has no {} or {}-1 data", name, name));
    return out;
  }

  void header() {
    CaptureHeader h;
    h.format = "sigrok-session";
    // a whole number of femtoseconds a sample: ticks are samples; else (and
    // for analog channels, whose edges fall between samples) picoseconds, as
    // the CSV readers' (femtoseconds would end a session at 77 minutes)
    const bool exact = 1'000'000'000'000'000ull % rate_ == 0 && analogs_.empty();
    period_fs_ = exact ? 1'000'000'000'000'000ull / rate_ : 0;
    h.timescale = Timescale{static_cast<Femtos>(exact ? period_fs_ : kFsPerTick)};
    struct Chan {
      bool analog;
      std::uint32_t n;
    };
    std::vector<Chan> chans;
    auto declare = [&](bool analog, std::uint32_t n, const std::pair<std::string, std::uint32_t>& p) {
      VarInfo v;
      v.id = fmt::format("{}{}", analog ? "analog" : "probe", n);  // the metadata's key
      v.type = analog ? "analog" : "logic";
      v.name = v.path = p.first;
      v.number = static_cast<int>(n) - 1;
      v.signal = static_cast<std::uint32_t>(h.vars.size());
      v.line = p.second;
      h.vars.push_back(v);
      chans.push_back({analog, n});
    };
    for (auto& [n, p] : probes_) declare(false, n, p);
    for (auto& [n, p] : analogs_) declare(true, n, p);
    h.signal_count = static_cast<std::uint32_t>(h.vars.size());
    const std::vector<Probe> probes = sink_.on_header(h);
    if (probes.empty()) return;
    // what each probe follows: a bit of the logic sample, or an analog channel
    std::vector<std::pair<std::size_t, int>> logic;  // probe, bit
    for (std::size_t k = 0; k < probes.size(); ++k) {
      if (probes[k].signal >= chans.size()) fail(file_, 0, "no such channel in the session");
      const Chan c = chans[probes[k].signal];
      if (probes[k].bit > 0) fail(file_, 0, "a sigrok session's channels are one bit each");
      if (c.analog) {
        auto a = std::make_unique<Analog>();
        a->out = std::make_unique<ProbeOutput>(sink_, k);
        a->samples.emplace(EntryStream(z_, file_, chunks(fmt::format("analog-1-{}", c.n))), 4);
        a->edges = std::make_unique<AnalogEdges>(analog_, h.timescale, *a->out, sink_.analog_tap(k));
        analog_chans_.push_back(std::move(a));
      } else {
        logic.emplace_back(k, static_cast<int>(c.n - 1));
      }
    }
    std::optional<Samples> logic_samples;
    if (!logic.empty()) logic_samples.emplace(EntryStream(z_, file_, chunks(capturefile_)), unitsize_);
    sink_.on_start(0);
    sink_.on_resolution(exact ? static_cast<Femtos>(period_fs_) : static_cast<Femtos>(1'000'000'000'000'000ull / rate_));
    std::vector<int> last(logic.size(), -1);
    std::uint64_t i = 0;
    const std::uint64_t max_samples = max_sample_count();
    for (;; ++i) {
      bool any = false;
      const Tick t = tick_of(i);
      if (logic_samples) {
        const unsigned char* s = logic_samples->next();
        if (s) {
          any = true;
          for (std::size_t k = 0; k < logic.size(); ++k) {
            const int bit = logic[k].second;
            const int level = (s[bit / 8] >> (bit % 8)) & 1;
            if (level != last[k]) {
              last[k] = level;
              sink_.on_value(logic[k].first, t, Value{static_cast<std::uint64_t>(level), true}, 0);
            }
          }
        } else if (logic_end_ < 0) {
          logic_end_ = static_cast<std::int64_t>(i);
        }
      }
      for (auto& a : analog_chans_) {
        const unsigned char* s = a->samples->next();
        if (!s) {
          if (a->end < 0) a->end = static_cast<std::int64_t>(i);
          continue;
        }
        any = true;
        float v;
        std::memcpy(&v, s, 4);  // little endian, as every machine servoscope runs on
        a->edges->sample(t, std::isfinite(v) ? static_cast<double>(v) : std::nan(""), 0);
      }
      if (!any) break;
      if (i >= max_samples)
        fail(file_, 0, fmt::format("the session runs past 2^62 ticks at {} Hz ({}): longer than servoscope holds", rate_,
                                 format_clock(static_cast<__int128>(kMaxTick) * h_timescale_fs(), 0)));
    }
    for (auto& a : analog_chans_) a->edges->finish();
    if (logic_samples && logic_samples->cut())
      warnings_.add({file_, 0, 0}, fmt::format("the logic data ends inside a sample of {} bytes: the last is dropped", unitsize_));
    std::int64_t shortest = -1, longest = -1;
    auto note = [&](std::int64_t n) {
      if (n < 0) return;
      shortest = shortest < 0 ? n : std::min(shortest, n);
      longest = std::max(longest, n);
    };
    note(logic_end_);
    for (auto& a : analog_chans_) note(a->end);
    if (shortest != longest)
      warnings_.add({file_, 0, 0}, fmt::format("the channels hold {} to {} samples: the shorter ones end early", shortest, longest));
    sink_.on_end(0, tick_of(i > 0 ? i - 1 : 0));
  }

  std::uint64_t max_sample_count() const {
    // the last sample's tick within kMaxTick (base/time.hpp)
    if (period_fs_) return static_cast<std::uint64_t>(kMaxTick);
    return static_cast<std::uint64_t>(static_cast<unsigned __int128>(kMaxTick) * rate_ / kPsPerSecond);
  }

  std::uint64_t h_timescale_fs() const { return period_fs_ ? period_fs_ : kFsPerTick; }

  Tick tick_of(std::uint64_t i) const {
    if (period_fs_) return static_cast<Tick>(i);
    return static_cast<Tick>(static_cast<unsigned __int128>(i) * kPsPerSecond / rate_);
  }

  struct Analog {
    std::unique_ptr<ProbeOutput> out;
    std::optional<Samples> samples;
    std::unique_ptr<AnalogEdges> edges;
    std::int64_t end = -1;
  };

  zip_t* z_;
  const std::string& file_;
  CaptureSink& sink_;
  Warnings& warnings_;
  const AnalogOptions& analog_;
  std::string capturefile_;
  std::uint64_t rate_ = 0, period_fs_ = 0;
  std::uint32_t unitsize_ = 0, total_probes_ = 0;
  std::map<std::uint32_t, std::pair<std::string, std::uint32_t>> probes_, analogs_;  // N → name, metadata line
  std::vector<std::unique_ptr<Analog>> analog_chans_;
  std::int64_t logic_end_ = -1;
};

void read_archive(zip_t* z, const std::string& file, CaptureSink& sink, Warnings& warnings, const AnalogOptions& analog) {
  std::unique_ptr<zip_t, ZipCloser> owned(z);
  SessionReader(z, file, sink, warnings, analog).read();
}

std::string zip_error_text(int code) {
  zip_error_t e;
  lz().error_init_with_code(&e, code);
  std::string s = lz().error_strerror(&e);
  lz().error_fini(&e);
  return s;
}

}  // namespace

void read_sigrok_session(const std::string& file, CaptureSink& sink, Warnings& warnings, const AnalogOptions& analog) {
  zip::library(file);
  int err = 0;
  zip_t* z = lz().open(file.c_str(), ZIP_RDONLY, &err);
  if (!z) fail(file, 0, fmt::format("not a readable zip archive (a sigrok session is one): {}", zip_error_text(err)));
  read_archive(z, file, sink, warnings, analog);
}

void read_sigrok_session_bytes(std::string_view bytes, const std::string& file, CaptureSink& sink, Warnings& warnings,
                               const AnalogOptions& analog) {
  zip::library(file);
  zip_error_t e;
  lz().error_init(&e);
  zip_source_t* src = lz().source_buffer_create(bytes.data(), bytes.size(), 0, &e);
  if (!src) {
    lz().error_fini(&e);
    fail(file, 0, "cannot read the archive from memory");
  }
  zip_t* z = lz().open_from_source(src, ZIP_RDONLY, &e);
  if (!z) {
    lz().source_free(src);
    const std::string why = lz().error_strerror(&e);
    lz().error_fini(&e);
    fail(file, 0, "not a readable zip archive (a sigrok session is one): " + why);
  }
  lz().error_fini(&e);
  read_archive(z, file, sink, warnings, analog);
}

}  // namespace servoscope
