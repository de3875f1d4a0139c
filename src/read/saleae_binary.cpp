#include "servoscope/read/saleae_binary.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

namespace servoscope {
namespace {

constexpr Femtos kFsPerTick = 1000;  // picoseconds, as the CSV readers' ticks
// the latest instant, in seconds, that kMaxTick picoseconds hold (53 days)
constexpr double kMaxSeconds = static_cast<double>(kMaxTick) / 1e12 * (1 - 1e-9);

class SaleaeBinaryReader final : public Reader {
 public:
  SaleaeBinaryReader(std::string file, CaptureSink& sink, const AnalogOptions& analog)
      : file_(std::move(file)), sink_(sink), analog_(analog) {}

  void feed(std::string_view chunk) override {
    while (!chunk.empty() && !done_) {
      // gather the next field (at most 40 bytes: a chunk or waveform header)
      const std::size_t take = std::min(need_ - have_, chunk.size());
      std::memcpy(buf_ + have_, chunk.data(), take);
      have_ += take;
      offset_ += take;
      chunk.remove_prefix(take);
      if (have_ == need_) {
        have_ = 0;
        step();
      }
    }
  }

  void finish() override {
    if (done_) return;
    if (state_ == State::header)
      fail(offset_, "a file this short is no Saleae binary export (the header is 16 bytes)");
    if (state_ != State::tail)
      fail(offset_, state_ == State::items
                        ? fmt::format("the file ends inside its data: {} more {} announced", items_left_,
                                      analog_data_ ? "samples" : "transitions")
                        : std::string("the file ends inside a chunk's header"));
    end();
  }

  bool done() const override { return done_; }

 private:
  enum class State { header, count, block, items, tail };

  [[noreturn]] void fail(std::uint64_t at, const std::string& why) const {
    throw InputError({file_, 0, 0}, fmt::format("byte {}: {}", at, why));
  }

  template <class T>
  T get(std::size_t at) const {
    T v;
    std::memcpy(&v, buf_ + at, sizeof v);  // little endian, as every machine servoscope runs on
    return v;
  }

  Tick tick_of(double seconds, const char* what) const {
    if (!std::isfinite(seconds) || std::fabs(seconds) > kMaxSeconds)
      fail(offset_, fmt::format("{} {} s is not a time servoscope can hold (finite, within 53 days)", what, seconds));
    return static_cast<Tick>(std::llround(seconds * 1e12));
  }

  void step() {
    switch (state_) {
      case State::header: return header();
      case State::block: return block();
      case State::items: return item();
      case State::count: return count();
      case State::tail: fail(offset_ - 1, "bytes after the data the header announced: not one Saleae export");
    }
  }

  void header() {
    if (std::memcmp(buf_, "<SALEAE>", 8) != 0) fail(0, "no <SALEAE> identifier: not a Saleae binary export");
    version_ = get<std::int32_t>(8);
    const std::int32_t type = get<std::int32_t>(12);
    if (version_ != 0 && version_ != 1) fail(8, fmt::format("version {}: servoscope reads versions 0 and 1", version_));
    if (type != 0 && type != 1) fail(12, fmt::format("type {}: neither digital (0) nor analog (1)", type));
    analog_data_ = type == 1;
    announce();
    if (done_) return;
    if (version_ == 0) {
      blocks_left_ = 1;
      expect_block();
    } else {
      state_ = State::count;  // the chunk or waveform count first
      need_ = 8;
    }
  }

  // the channel, named from the file as Logic 2 names it
  void announce() {
    CaptureHeader h;
    h.format = "saleae-binary";
    h.timescale = Timescale{kFsPerTick};
    VarInfo v;
    const std::string stem = std::filesystem::path(file_).stem().string();
    const std::string prefix = analog_data_ ? "analog_" : "digital_";
    int n = -1;
    if (stem.starts_with(prefix) && stem.size() > prefix.size() &&
        stem.find_first_not_of("0123456789", prefix.size()) == std::string::npos && stem.size() - prefix.size() <= 4)
      n = std::stoi(stem.substr(prefix.size()));
    v.name = v.path = n >= 0 ? fmt::format("Channel {}", n) : std::string(analog_data_ ? "analog" : "digital");
    v.number = n;
    v.id.assign(1, '0');  // not = "0": GCC 12 at -O3 warns of a false -Wrestrict overlap there
    v.type = analog_data_ ? "analog" : "logic";
    v.line = 1;
    h.vars.push_back(v);
    h.signal_count = 1;
    const auto probes = sink_.on_header(h);
    if (probes.empty()) {
      done_ = true;
      return;
    }
    if (analog_data_) {
      edges_.emplace(analog_, h.timescale, out_, sink_.analog_tap(0));
    }
  }

  void expect_block() {
    state_ = State::block;
    need_ = analog_data_ ? (version_ == 0 ? 32 : 40) : (version_ == 0 ? 28 : 36);
  }

  void count() {  // version 1: how many chunks or waveforms
    blocks_left_ = get<std::uint64_t>(0);
    if (blocks_left_ == 0) fail(offset_ - 8, "no data chunk in the file");
    expect_block();
  }

  void block() {
    --blocks_left_;
    if (analog_data_) {
      double begin = 0, rate = 0;
      std::uint64_t down = 1, n = 0;
      if (version_ == 0) {
        begin = get<double>(0);
        rate = static_cast<double>(get<std::uint64_t>(8));
        down = get<std::uint64_t>(16);
        n = get<std::uint64_t>(24);
      } else {
        begin = get<double>(0);
        rate = get<double>(16);
        const std::int64_t d = get<std::int64_t>(24);
        down = d > 0 ? static_cast<std::uint64_t>(d) : 0;
        n = get<std::uint64_t>(32);
      }
      if (!(rate > 0 && rate < 1e15) || down == 0 || down > (1u << 30))
        fail(offset_, fmt::format("sample rate {} Hz with downsample {}: not a sampled waveform", rate, down));
      period_s_ = static_cast<double>(down) / rate;
      begin_s_ = begin;
      sample_ = 0;
      items_left_ = n;
      if (first_) start(tick_of(begin, "the begin time"), femtos_from_seconds(period_s_));
      else gap(tick_of(begin, "the begin time"));
    } else {
      const std::uint32_t initial = get<std::uint32_t>(0);
      const std::size_t at = version_ == 0 ? 4 : 12;
      const double rate = version_ == 0 ? 0 : get<double>(4);
      const double begin = get<double>(at), end = get<double>(at + 8);
      items_left_ = get<std::uint64_t>(at + 16);
      if (initial > 1) fail(offset_, fmt::format("initial state {}: neither 0 nor 1", initial));
      const Tick b = tick_of(begin, "the begin time");
      chunk_end_ = tick_of(end, "the end time");
      if (chunk_end_ < b) fail(offset_, "the chunk ends before it begins");
      if (first_) start(b, rate > 0 && rate < 1e15 ? femtos_from_seconds(1 / rate) : 0);
      else gap(b);
      level_ = static_cast<int>(initial);
      value(b, level_);
    }
    if (items_left_ == 0) return after_block();
    state_ = State::items;
    need_ = analog_data_ ? 4 : 8;
  }

  void start(Tick t, Femtos resolution) {
    first_ = false;
    start_ = last_ = t;
    sink_.on_start(t);
    if (resolution > 0) sink_.on_resolution(resolution);
  }

  // a gap between chunks: no data there, so the level is unknown until the next one
  void gap(Tick next_begin) {
    if (next_begin < last_) fail(offset_, "a chunk begins before the one before it ends");
    if (analog_data_) {
      edges_->finish();  // the waveform ends: no edge is drawn across the gap
      edges_.emplace(analog_, Timescale{kFsPerTick}, out_, TapWindow{});
    } else if (next_begin > last_) {
      sink_.on_value(0, last_, Value{0, false}, 0);
    }
  }

  void value(Tick t, int level) {
    last_ = t;
    sink_.on_value(0, t, Value{static_cast<std::uint64_t>(level), true}, 0);
  }

  void item() {
    --items_left_;
    if (analog_data_) {
      const float v = get<float>(0);
      const Tick t = tick_of(begin_s_ + static_cast<double>(sample_++) * period_s_, "a sample's time");
      if (t < last_) fail(offset_, "the samples' times go backwards");
      last_ = t;
      edges_->sample(t, std::isfinite(v) ? static_cast<double>(v) : std::nan(""), 0);
    } else {
      const Tick t = tick_of(get<double>(0), "a transition time");
      if (t < last_) fail(offset_ - 8, fmt::format("transition at {:.9f} s goes back from the one before", t * 1e-12));
      level_ ^= 1;
      value(t, level_);
    }
    if (items_left_ == 0) after_block();
  }

  void after_block() {
    if (!analog_data_) last_ = std::max(last_, chunk_end_);
    if (blocks_left_ > 0) return expect_block();
    state_ = State::tail;  // only the end of the file may follow
    need_ = 1;
  }

  void end() {
    if (analog_data_ && edges_) edges_->finish();
    sink_.on_end(start_, last_);
    done_ = true;
  }

  std::string file_;
  CaptureSink& sink_;
  const AnalogOptions analog_;  // a copy: make_reader's default argument is a temporary
  State state_ = State::header;
  unsigned char buf_[48];
  std::size_t need_ = 16, have_ = 0;
  std::uint64_t offset_ = 0;
  std::int32_t version_ = 0;
  bool analog_data_ = false, first_ = true, done_ = false;
  std::uint64_t blocks_left_ = 0, items_left_ = 0, sample_ = 0;
  double period_s_ = 0, begin_s_ = 0;
  Tick start_ = 0, last_ = 0, chunk_end_ = 0;
  int level_ = 0;
  ProbeOutput out_{sink_, 0};
  std::optional<AnalogEdges> edges_;
};

}  // namespace

std::unique_ptr<Reader> make_saleae_binary_reader(std::string file, CaptureSink& sink, Warnings&,
                                                  const AnalogOptions& analog) {
  return std::make_unique<SaleaeBinaryReader>(std::move(file), sink, analog);
}

}  // namespace servoscope
