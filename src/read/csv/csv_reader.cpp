#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstring>

#include "csv_fast_row.hpp"
#include "csv_layout.hpp"
#include "servoscope/read/pieces.hpp"
#include "servoscope/base/units.hpp"
#include "servoscope/read/csv_reader.hpp"
#include "servoscope/read/signal_select.hpp"

namespace servoscope {
namespace {

constexpr std::size_t kHeadLines = 64;     // a header is read from at most this many lines
constexpr std::size_t kMaxCsvLine = 1u << 20;
constexpr std::size_t kMaxChannels = 4096;  // instruments have 1 to 64; a data logger a few hundred
constexpr Femtos kFsPerTick = 1000;        // CSV times are picoseconds

// The fast path's rows of one piece, as a worker read them, in blocks of
// kBlock rows (the last may be shorter). Each block has its value range,
// so that the edge pass can skip one that stays beyond the quiet bound on
// its settled level in one step. Once the levels are known, a worker keeps
// the rows only of the blocks that can make an edge (the rest is most of a
// servo record: a pulse's two edges in 20 000 samples); should the edge
// pass not skip a block whose rows were not kept, it parses them again
// from the piece's text, which is still in memory. The fast path's values
// are finite (a mantissa below 2^53, |exponent| ≤ 22, a scale the fast
// path checked), so a block's range is never NaN.
struct CsvPiece final : ParsedPiece {
  struct Row {
    Tick t;
    double v;  // scaled
  };
  static constexpr std::size_t kBlock = 32;
  static constexpr std::size_t kNotKept = SIZE_MAX;
  struct Block {
    double lo, hi;
    Tick t_last;
    double v_last;
    std::size_t begin;  // its first row's offset in the piece
    std::size_t first;  // its first row in `rows`, or kNotKept
    std::uint32_t n;    // rows
    // rows that repeat the time of the row before them in the piece (the
    // piece's first row is compared on replay), and the first of them:
    // what a skipped block tells the coarse-time doubt in place of its rows
    std::uint32_t repeats, first_repeat;
  };
  // The kept rows, rows[0, kept): a plain buffer, which a block's rows are
  // written to before it is known whether they are kept (no size to keep
  // up per row, as a vector's push_back has to).
  std::unique_ptr<Row[]> rows;
  std::size_t kept = 0, room = 0;
  std::vector<Block> blocks;
  Tick first_t = 0;        // the first row's time (when there is a block)
  std::size_t parsed = 0;  // bytes they span

  // Room for n more rows after the kept ones.
  Row* at_end(std::size_t n) {
    if (kept + n > room) {
      const std::size_t more = std::max(kept + n, 2 * room);
      auto bigger = std::make_unique_for_overwrite<Row[]>(more);
      if (kept) std::memcpy(bigger.get(), rows.get(), kept * sizeof(Row));
      rows = std::move(bigger);
      room = more;
    }
    return rows.get() + kept;
  }
};

class CsvReader final : public Reader, public Splittable {
 public:
  CsvReader(std::string dialect, std::string file, CaptureSink& sink, Warnings& w, const AnalogOptions& a)
      : dialect_(std::move(dialect)), file_(std::move(file)), sink_(sink), warnings_(w), analog_(a) {}

  void feed(std::string_view chunk) override {
    if (done_) return;
    const char* b = chunk.data();
    const char* e = b + chunk.size();
    while (b < e && !done_) {
      if (fast_ && tail_.empty() && rows_ >= 2) {
        b = fast_rows(b, e);
        if (b == e) return;
      }
      const char* nl = static_cast<const char*>(std::memchr(b, '\n', static_cast<std::size_t>(e - b)));
      if (!nl) {
        tail_.append(b, e);
        if (tail_.size() > kMaxCsvLine) throw InputError({file_, line_ + 1, 0}, "line longer than 1 MiB: not a CSV export");
        return;
      }
      if (tail_.empty()) {
        line(std::string_view(b, static_cast<std::size_t>(nl - b)));
      } else {
        tail_.append(b, nl);
        line(tail_);
        tail_.clear();
      }
      b = nl + 1;
    }
  }

  void finish() override {
    if (done_) return;
    if (!tail_.empty()) {
      line(tail_);
      tail_.clear();
    }
    if (in_head_) start_body();
    if (done_) return;
    if (rows_ == 0) throw InputError({file_, line_, 0}, "no data rows after the header");
    for (std::size_t k = 0; k < chans_.size(); ++k) {
      Chan& c = chans_[k];
      if (!c.edges) continue;
      c.edges->finish();
      if (c.edges->flat())
        warnings_.add({file_, 0, 0}, fmt::format("column {} stays at one level: no edges (is it the servo signal?)",
                                                 c.col + 1));
    }
    if (skipped_ == 1) warnings_.add(first_skipped_, "empty value: row skipped");
    if (skipped_ > 1)
      warnings_.add(first_skipped_, fmt::format("empty values: {} rows skipped, the first here{}", skipped_,
                                                L_.uniform ? " (each keeps its place in the header's timing)" : ""));
    // More than 1 % of the record missing: an edge inside a hole is timed
    // across it, so the widths are not the instrument's.
    if (skipped_ * 100 > rows_ + skipped_)
      sink_.on_doubt("rows",
                     fmt::format("{} of {} rows have no value: an edge that falls in a hole is interpolated across it",
                                 skipped_, rows_ + skipped_),
                     first_skipped_.line);
    for (const Chan& c : chans_)
      if (c.invalid)
        warnings_.add({file_, c.first_invalid, static_cast<std::uint32_t>(0)},
                      fmt::format("column {}: {} sample{} NaN, ±Inf or overrange (≥ 9.9E+37, the instruments' mark for "
                                  "beyond the ADC's range), the first here: left out of the levels, and no pulse is "
                                  "measured across {}",
                                  c.col + 1, c.invalid, c.invalid == 1 ? " is" : "s are", c.invalid == 1 ? "it" : "them"));
    if (repeats_) {
      const std::string why = fmt::format(
          "{} of {} rows repeat the time stamp before them, the first here: the time column is printed with fewer "
          "digits than the samples need, so edge times and widths are off by up to a printed step",
          repeats_, rows_);
      warnings_.add({file_, first_repeat_, 0}, why);
      sink_.on_doubt("time", why, first_repeat_);
    }
    check_time_column();
    sink_.on_end(first_t_, last_t_);
  }

  bool done() const override { return done_; }

 private:
  struct Chan {
    std::size_t col = 0;
    double scale = 1;
    std::unique_ptr<ProbeOutput> out;
    std::unique_ptr<AnalogEdges> edges;  // analog channels
    int last_level = -2;                 // digital channels
    std::uint64_t invalid = 0;           // NaN, ±Inf, overrange samples
    std::uint32_t first_invalid = 0;     // their first line
  };

  // Whole `time,value[,…]` rows from p, as many as it can; returns where it
  // stopped: the end, a row cut by the chunk's end, or a row it declines for
  // the general path (which reads it, or reports what is wrong with it).
  const char* fast_rows(const char* p, const char* const e) {
    AnalogEdges& edges = *chans_[0].edges;
    const double scale = chans_[0].scale;
    const char sep = L_.sep;
    const int exp10 = static_cast<int>(time_exp10_);
    while (p < e) {
      Tick t;
      double v;
      const char* q = fast_row(p, e, sep, exp10, t, v);
      if (!q || t < last_t_) return p;
      fast_sample(edges, t, v * scale);
      p = q;
    }
    return p;
  }

  // A fast-path row, its value scaled, counted and given to the edges.
  void fast_sample(AnalogEdges& edges, Tick t, double v) {
    ++line_;
    if (t == last_t_ && repeats_++ == 0) first_repeat_ = line_;  // the coarse-time doubt, as the general path counts it
    last_t_ = t;
    ++rows_;
    edges.sample(t, v, line_);
  }

  // One row `time,value[,…]\n` at p: its time and value, and the next row's
  // start; null when the row is cut by `e` or is one for the general path.
  static const char* fast_row(const char* p, const char* const e, char sep, int exp10, Tick& t, double& v) {
    Decimal dt, dv;
    const char* q = csv::scan_decimal(p, e, sep, dt);
    if (!q || q == e || *q != sep) return nullptr;
    q = csv::scan_decimal(q + 1, e, sep, dv);
    if (!q) return nullptr;
    if (q < e && *q == '\r') ++q;
    if (q == e) return nullptr;
    if (*q != '\n') {
      if (*q != sep) return nullptr;
      q = static_cast<const char*>(std::memchr(q, '\n', static_cast<std::size_t>(e - q)));
      if (!q) return nullptr;
    }
    if (!picos_of(dt, exp10, t) || !decimal_to_double(dv, v)) return nullptr;
    return q + 1;
  }

 public:
  // ---- pieces (read/pieces.hpp): the fast path's rows, from any row -------
  Splittable* splittable() override { return this; }
  bool can_split() const override { return fast_ && tail_.empty() && rows_ >= 2 && !done_ && !in_head_; }
  bool starts_piece(const char*, const char*) const override { return true; }

  void parse(std::string_view piece, std::unique_ptr<ParsedPiece>& parsed) const override {
    if (!parsed) parsed = std::make_unique<CsvPiece>();
    auto* out = static_cast<CsvPiece*>(parsed.get());
    out->kept = 0;
    out->blocks.clear();
    // room for a piece of rows of 16 bytes or more at once: grown by
    // doubling, the rows were copied and faulted in afresh at every step
    out->at_end(piece.size() / 16 + CsvPiece::kBlock);
    out->blocks.reserve(piece.size() / (16 * CsvPiece::kBlock) + 1);
    // the quiet bounds, once the reading thread has published them
    const bool bounds = quiet_known_.load(std::memory_order_acquire);
    const double qlo = bounds ? quiet_lo_ : 0, qhi = bounds ? quiet_hi_ : 0;
    const double scale = chans_[0].scale;
    const char sep = L_.sep;
    const int exp10 = static_cast<int>(time_exp10_);
    const char* p = piece.data();
    const char* const e = p + piece.size();
    Tick last = INT64_MIN;
    bool any = false;  // a row before, in this piece
    while (true) {
      // a block's rows, written after the kept ones; its range as they go by
      CsvPiece::Row* r = out->at_end(CsvPiece::kBlock);
      const std::size_t begin = static_cast<std::size_t>(p - piece.data());
      double lo = INFINITY, hi = -INFINITY;
      std::uint32_t n = 0, repeats = 0, first_repeat = 0;
      while (n < CsvPiece::kBlock) {
        Tick t;
        double v;
        const char* q = fast_row(p, e, sep, exp10, t, v);
        if (!q || t < last) break;
        if (any && t == last && repeats++ == 0) first_repeat = n;
        any = true;
        v *= scale;
        r[n++] = {t, v};
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
        last = t;
        p = q;
      }
      if (n == 0) break;
      if (out->blocks.empty()) out->first_t = r[0].t;
      // a block wholly beyond one quiet bound will be skipped: its rows go
      const bool quiet = bounds && (lo > qhi || hi < qlo);
      out->blocks.push_back(
          {lo, hi, r[n - 1].t, r[n - 1].v, begin, quiet ? CsvPiece::kNotKept : out->kept, n, repeats, first_repeat});
      if (!quiet) out->kept += n;
      if (n < CsvPiece::kBlock) break;
    }
    out->parsed = static_cast<std::size_t>(p - piece.data());
  }

  std::size_t replay(ParsedPiece& parsed, std::string_view piece) override {
    auto& p = static_cast<CsvPiece&>(parsed);
    if (!can_split() || (!p.blocks.empty() && p.first_t < last_t_)) {
      feed(piece);
      return 0;
    }
    AnalogEdges& edges = *chans_[0].edges;
    // the edge pass, in file order; a block that stays on the settled level
    // in one step (what each of its samples would do, done once)
    for (const CsvPiece::Block& blk : p.blocks) {
      if (edges.skip_quiet(blk.lo, blk.hi, blk.t_last, blk.v_last)) {
        std::uint32_t repeats = blk.repeats, first = blk.first_repeat;
        if (&blk == &p.blocks.front() && p.first_t == last_t_) ++repeats, first = 0;
        if (repeats && repeats_ == 0) first_repeat_ = line_ + 1 + first;
        repeats_ += repeats;
        line_ += blk.n;
        rows_ += blk.n;
        last_t_ = blk.t_last;
        continue;
      }
      if (blk.first != CsvPiece::kNotKept) {
        for (std::size_t i = blk.first; i < blk.first + blk.n; ++i) fast_sample(edges, p.rows[i].t, p.rows[i].v);
        continue;
      }
      // not skipped after all: its rows again from the text, as the worker read them
      const char* r = piece.data() + blk.begin;
      const char* const e = piece.data() + piece.size();
      for (std::uint32_t i = 0; i < blk.n; ++i) {
        Tick t;
        double v;
        r = fast_row(r, e, L_.sep, static_cast<int>(time_exp10_), t, v);
        fast_sample(edges, t, v * chans_[0].scale);
      }
    }
    // the rest (a row the fast path declines, or a last row without a
    // newline) as the one-pass reader reads it
    if (p.parsed < piece.size()) feed(piece.substr(p.parsed));
    if (!quiet_known_.load(std::memory_order_relaxed) && edges.quiet_bounds(quiet_lo_, quiet_hi_))
      quiet_known_.store(true, std::memory_order_release);
    return p.parsed;
  }

 private:
  void line(std::string_view text) {
    ++line_;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (line_ == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    if (in_head_) {
      head_text_.emplace_back(text);
      if (head_text_.size() >= kHeadLines) start_body();
      return;
    }
    data(text, line_);
  }

  void start_body() {
    in_head_ = false;
    std::vector<csv::HeadLine> head;
    for (std::size_t i = 0; i < head_text_.size(); ++i)
      head.push_back({head_text_[i], static_cast<std::uint32_t>(i + 1)});
    L_ = csv::parse_header(dialect_, file_, head);
    if (L_.channels.size() > kMaxChannels)
      fail(static_cast<std::uint32_t>(std::max<std::size_t>(1, L_.first_data)), 0,
           fmt::format("{} channels: more than {}, not a capture servoscope reads", L_.channels.size(), kMaxChannels));

    CaptureHeader h;
    h.format = L_.dialect;
    h.timescale = Timescale{kFsPerTick};
    h.first_is_default = true;
    for (std::size_t i = 0; i < L_.channels.size(); ++i) {
      VarInfo v;
      v.id = std::to_string(L_.channels[i].col + 1);
      v.type = L_.digital ? "logic" : "analog";
      v.name = v.path = L_.channels[i].name;
      v.number = instrument_number(v.name);
      v.signal = static_cast<std::uint32_t>(i);
      v.line = 1;
      h.vars.push_back(v);
    }
    h.signal_count = static_cast<std::uint32_t>(h.vars.size());
    const std::vector<Probe> probes = sink_.on_header(h);
    if (probes.empty()) {
      done_ = true;
      return;
    }
    for (std::size_t k = 0; k < probes.size(); ++k) {
      const csv::Channel& c = L_.channels.at(probes[k].signal);
      Chan ch;
      ch.col = c.col;
      ch.scale = c.scale;
      ch.out = std::make_unique<ProbeOutput>(sink_, k);
      if (!L_.digital) ch.edges = std::make_unique<AnalogEdges>(analog_, Timescale{kFsPerTick}, *ch.out, sink_.analog_tap(k));
      need_cols_ = std::max(need_cols_, c.col + 1);
      chans_.push_back(std::move(ch));
    }
    if (L_.has_time_col) need_cols_ = std::max(need_cols_, L_.time_col + 1);
    fields_.resize(need_cols_);
    starts_.resize(need_cols_);
    values_.resize(chans_.size());
    time_exp10_ = std::round(std::log10(L_.time_scale));
    time_exp10_ok_ = std::fabs(std::pow(10.0, time_exp10_) / L_.time_scale - 1) < 1e-12;
    if (L_.uniform) {
      // a header-timed record's interval and start as a capture can have
      // them: beyond, the header is damaged and t0 + n·dt would leave 64 bits
      if (!(L_.dt > 0) || L_.dt > kMaxInterval)
        fail(0, 0, fmt::format("the header gives a sample interval {}: not one of a capture (0 < interval ≤ 1000 s)",
                               L_.dt > 0 ? "of more than 1000 s" : "of 0 s or less"));
      if (L_.t0 <= -kMaxT0Fs || L_.t0 >= kMaxT0Fs)
        fail(0, 0, L_.t0 == INT64_MAX || L_.t0 == -INT64_MAX
                       ? std::string("the header puts the record's start more than 9200 s from its trigger: beyond the "
                                     "longest capture servoscope times exactly")
                       : fmt::format("the header puts the record's start at {} s: beyond ±9200 s, the longest capture "
                                     "servoscope times exactly", seconds_from_femtos(L_.t0)));
      sink_.on_resolution(L_.dt);
      t0_fs_ = L_.t0;
    }
    // the hot path: one analog channel right after a time column in units of 10^k s
    // (a scale well inside a double's range keeps every value it makes finite)
    fast_ = !L_.digital && !L_.uniform && L_.has_time_col && L_.time_col == 0 && !L_.decimal_comma && chans_.size() == 1 &&
            chans_[0].col == 1 && chans_[0].edges && time_exp10_ok_ && std::fabs(chans_[0].scale) < 1e200;
    for (std::size_t i = L_.first_data; i < head_text_.size(); ++i) data(head_text_[i], static_cast<std::uint32_t>(i + 1));
    head_text_.clear();
    head_text_.shrink_to_fit();
  }

  [[noreturn]] void fail(std::uint32_t line, std::size_t col, const std::string& msg) const {
    throw InputError({file_, line, static_cast<std::uint32_t>(col)}, msg);
  }

  void data(std::string_view text, std::uint32_t line) {
    if (text.empty() || ((text.front() == ' ' || text.front() == '\t') && csv::trim(text).empty())) return;
    if (text.front() == ';' || text.front() == '#') return;  // comments
    // split only as far as the columns needed (a few fields: no allocation)
    std::size_t n = 0;
    const char* p = text.data();
    const char* const end = p + text.size();
    const char sep = L_.sep;  // a local: the compiler cannot keep a member in a register across char stores
    const std::size_t need = need_cols_;
    while (n < need) {
      // a plain loop: the fields are short (a logic level is one character),
      // and a call to memchr per field costs more than the scan
      const char* q = p;
      while (q != end && *q != sep) ++q;
      starts_[n] = static_cast<std::size_t>(p - text.data());
      std::string_view f(p, static_cast<std::size_t>(q - p));
      // most fields need no trimming: test the ends before calling trim
      if (!f.empty() && (f.front() <= ' ' || f.front() == '"' || f.back() <= ' ' || f.back() == '"')) f = csv::trim(f);
      fields_[n++] = f;
      if (q == end) break;
      p = q + 1;
    }
    if (n < need_cols_) fail(line, 0, fmt::format("{} fields where {} are needed (a truncated row?)", n, need_cols_));
    // values first: a row with an empty value is skipped as a whole
    for (std::size_t k = 0; k < chans_.size(); ++k) {
      const Chan& c = chans_[k];
      std::string_view f = fields_[c.col];
      double v = 0;
      if (f.empty()) return skip_row(line, starts_[c.col] + 1);
      if (L_.digital && f.size() == 1) {
        // a logic analyser's 0, 1 or X (unknown): the common cell, read
        // without the number parser, so that each further channel costs little
        if (f[0] == '0' || f[0] == '1') {
          values_[k] = (f[0] - '0') * c.scale;
          continue;
        }
        if (f[0] == 'X' || f[0] == 'x') {
          values_[k] = NAN;
          continue;
        }
      }
      if (!parse_number(f, L_.decimal_comma, v))
        fail(line, starts_[c.col] + 1, fmt::format("'{}' is not a number", f.substr(0, 40)));
      if (!std::isfinite(v) || std::fabs(v) >= kOverrange) {
        // NaN, ±Inf, or Keysight's 9.9E+37 for a sample beyond the ADC's range:
        // marked invalid (NaN), which breaks the pulse train downstream
        if (chans_[k].invalid++ == 0) chans_[k].first_invalid = line;
        values_[k] = NAN;
        continue;
      }
      values_[k] = v * c.scale;
    }
    Tick t = 0;
    if (L_.uniform) {
      if (L_.t0_from_first_row && rows_ == 0)
        t0_fs_ = static_cast<__int128>(time_field(line)) * kFsPerTick - static_cast<__int128>(holes_) * L_.dt;
      t = sample_time(static_cast<std::uint64_t>(rows_ + holes_), line);
      if (L_.has_time_col) {
        last_time_text_.assign(fields_[L_.time_col]);
        last_time_line_ = line;
        last_rebuilt_ = t;
      }
    } else {
      t = time_field(line);
      if (rows_ > 0 && t < last_t_) fail(line, starts_[L_.time_col] + 1, "time goes backwards");
      if (rows_ > 0 && t == last_t_ && !L_.digital && repeats_++ == 0) first_repeat_ = line;
      if (rows_ == 0 && L_.resolution > 0) sink_.on_resolution(L_.resolution);
      if (rows_ == 1 && !L_.digital && !L_.resolution) {
        Femtos step;  // the rows' spacing; two rows hours apart: beyond every interval
        sink_.on_resolution(__builtin_mul_overflow(t - last_t_, kFsPerTick, &step) ? INT64_MAX / 2 : step);
      }
      if (rows_ == 0 && L_.digital && !L_.resolution) sink_.on_resolution(decimals_resolution(fields_[L_.time_col]));
    }
    if (rows_ == 0) {
      first_t_ = t;
      sink_.on_start(t);
    }
    last_t_ = t;
    ++rows_;
    for (std::size_t k = 0; k < chans_.size(); ++k) {
      Chan& c = chans_[k];
      const double v = values_[k];
      if (c.edges) {
        c.edges->sample(t, v, line);
      } else {
        const int level = std::isnan(v) ? -1 : (v >= 0.5 ? 1 : 0);
        if (level != c.last_level) {
          sink_.on_value(k, t, level < 0 ? Value{0, false} : Value{static_cast<std::uint64_t>(level), true}, line);
          c.last_level = level;
        }
      }
    }
  }

  // A row without a value is skipped; in a record timed by its header it
  // still takes its place (the sample interval goes on), so later samples
  // keep their times. All are told in one warning at the end.
  void skip_row(std::uint32_t line, std::size_t col) {
    if (skipped_++ == 0) first_skipped_ = {file_, line, static_cast<std::uint32_t>(col)};
    if (L_.uniform) ++holes_;
  }

  // Sample n of a record timed by its header: its start plus n intervals, in
  // 128-bit femtoseconds (an interval need not be whole picoseconds), floored
  // to a tick; refused beyond kMaxTick rather than wrapped.
  Tick sample_time(std::uint64_t n, std::uint32_t line) const {
    const __int128 fs = t0_fs_ + static_cast<__int128>(n) * L_.dt;
    const __int128 ps = fs >= 0 ? fs / kFsPerTick : -((-fs + kFsPerTick - 1) / kFsPerTick);
    if (ps <= -kMaxTick || ps >= kMaxTick)
      fail(line, 0, fmt::format("sample {} of the record, at the header's interval of {} s, is beyond 2^62 ps (53 days)",
                                n, seconds_from_femtos(L_.dt)));
    return static_cast<Tick>(ps);
  }

  // The row's time in ticks (picoseconds).
  Tick time_field(std::uint32_t line) {
    std::string_view f = fields_[L_.time_col];
    // exact decimal → femtoseconds when the unit is a power of ten (it always is)
    Decimal d;
    Tick t;
    if (time_exp10_ok_ && parse_decimal(f, L_.decimal_comma ? ',' : '.', d)) {
      // time stamps of epoch size (1.7e9 s in µs steps) are kept exact as
      // offsets from the first stamp, taken in decimal before any rounding
      if (offset_) {
        Decimal rel;
        if (decimal_difference(d, origin_, rel) && picos_of(rel, time_exp10_, t) && std::llabs(t) < kMaxTick) return t;
      } else if (picos_of(d, time_exp10_, t) && std::llabs(t) < kMaxTick) {
        return t;
      } else if (rows_ == 0 && !L_.uniform) {
        offset_ = true;
        origin_ = d;
        fast_ = false;  // the hot path reads absolute times only
        warnings_.add({file_, line, static_cast<std::uint32_t>(starts_[L_.time_col] + 1)},
                      fmt::format("time stamps of {} s (epoch time?): times are counted from this first stamp, "
                                  "exactly; start_s and every instant are relative to it",
                                  f.substr(0, 40)));
        return 0;
      }
    }
    double v = 0;
    if (!parse_number(f, L_.decimal_comma, v) || !std::isfinite(v)) {
      // a time printed with its unit ("0 ns", "20.5 us": Ikalogic
      // ScanaStudio's export) is that instant, whatever the header's unit
      if (!L_.decimal_comma && !offset_)
        if (auto u = parse_time_with_unit_ps(f); u && std::llabs(*u) < kMaxTick) return *u;
      fail(line, starts_[L_.time_col] + 1, fmt::format("time '{}' is not a number", f.substr(0, 40)));
    }
    if (!(std::fabs(v * L_.time_scale) < kMaxSeconds))
      fail(line, starts_[L_.time_col] + 1,
           fmt::format("time '{}' is beyond ±53 days (2^62 ps), the longest span servoscope holds", f.substr(0, 40)));
    return static_cast<Tick>(std::llround(v * L_.time_scale * 1e12));
  }

  // The precision a time column is printed with: 10^-decimals seconds.
  Femtos decimals_resolution(std::string_view f) const {
    // "12.5 us": the last digit's place in the cell's own unit
    double scale = L_.time_scale;
    if (const auto digits = f.find_last_of("0123456789"); digits != std::string_view::npos && digits + 1 < f.size()) {
      const auto unit = time_unit_femtos(f.substr(digits + 1));
      if (!unit) return 0;
      scale = static_cast<double>(*unit) * 1e-15;
      f = f.substr(0, digits + 1);
    }
    auto dot = f.find(L_.decimal_comma ? ',' : '.');
    if (dot == std::string_view::npos || f.find_first_of("eE") != std::string_view::npos) return 0;
    std::size_t d = f.size() - dot - 1;
    return femtos_from_seconds(std::pow(10.0, -static_cast<double>(d)) * scale);
  }

  // Where a header's sample interval rebuilt the time, the data's own time
  // column should agree with it at the end of the record.
  void check_time_column() {
    if (!L_.uniform || !L_.has_time_col || last_time_text_.empty()) return;
    double v = 0;
    if (!parse_number(last_time_text_, L_.decimal_comma, v)) return;
    // in seconds, not femtoseconds: the column may say anything, 1e300 too
    const double data = v * L_.time_scale;
    const double rebuilt = static_cast<double>(last_rebuilt_) / 1e12;
    if (!(std::fabs(data - rebuilt) <= seconds_from_femtos(L_.dt)))
      warnings_.add({file_, last_time_line_, 0},
                    fmt::format("the time column says {:.9g} s where the header's sample interval gives {:.9g} s; "
                                "the header's timing is used",
                                v * L_.time_scale, rebuilt));
  }

  std::string dialect_, file_;
  CaptureSink& sink_;
  Warnings& warnings_;
  AnalogOptions analog_;
  std::string tail_;
  std::uint32_t line_ = 0;
  bool in_head_ = true, done_ = false;
  std::vector<std::string> head_text_;
  csv::Layout L_;
  std::vector<Chan> chans_;
  std::size_t need_cols_ = 0;
  std::vector<std::string_view> fields_;
  std::vector<std::size_t> starts_;
  std::vector<double> values_;
  std::uint64_t rows_ = 0;
  std::uint64_t holes_ = 0;
  bool offset_ = false;                     // times counted from the first stamp (epoch-scale stamps)
  Decimal origin_;
  // a header's record start, in its femtoseconds: within ±9200 s of the trigger
  static constexpr Femtos kMaxT0Fs = 9'200'000'000'000'000'000;
  // a time stamp's reach (kMaxTick picoseconds, 53 days): beyond, stamps are offsets
  static constexpr double kMaxSeconds = static_cast<double>(kMaxTick) / 1e12 * (1 - 1e-9);
  static constexpr Femtos kMaxInterval = 1'000'000'000'000'000'000;     // 1000 s between samples
  std::uint64_t repeats_ = 0;               // rows whose time equals the row before (a coarse time column)
  std::uint32_t first_repeat_ = 0;                 // skipped rows of a header-timed record
  std::uint64_t skipped_ = 0;               // rows skipped for an empty value
  Location first_skipped_;
  static constexpr double kOverrange = 9.9e37;  // Keysight/Agilent write 9.9E+37 beyond the ADC's range
  Tick first_t_ = 0, last_t_ = 0;
  std::string last_time_text_;
  std::uint32_t last_time_line_ = 0;
  Tick last_rebuilt_ = 0;      // the last row's time, as the header's interval gives it
  __int128 t0_fs_ = 0;         // a header-timed record's start, in femtoseconds
  double time_exp10_ = 0;
  bool time_exp10_ok_ = false;
  bool fast_ = false;
  // the edges' quiet bounds for the workers: written once by the reading
  // thread, before quiet_known_ is set
  double quiet_lo_ = 0, quiet_hi_ = 0;
  std::atomic<bool> quiet_known_{false};
};

}  // namespace

std::unique_ptr<Reader> make_csv_reader(std::string dialect, std::string file, CaptureSink& sink, Warnings& warnings,
                                        const AnalogOptions& analog) {
  return std::make_unique<CsvReader>(std::move(dialect), std::move(file), sink, warnings, analog);
}

}  // namespace servoscope
