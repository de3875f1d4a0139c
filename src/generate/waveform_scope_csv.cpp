// Scope CSV exports: the analog model sampled on the record's grid, with
// noise and the 8-bit vertical quantisation of the instrument, written in the
// layout each instrument family uses (capture-formats.md), header rows,
// padding, separators and trailing commas included.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "analog_model.hpp"
#include "servoscope/generate/waveform.hpp"

namespace servoscope {

namespace {

constexpr std::int64_t kMaxSamples = 200'000'000;  // a 200 M-point record, ≈ 5 GB of CSV

struct Record {
  std::int64_t n = 0;        // samples
  Femtos dt = 0;             // sample interval
  std::int64_t trigger = 0;  // sample index of time 0
  double dt_s = 0, vscale = 1, voffset = 0;
  double time(std::int64_t i) const { return static_cast<double>(i - trigger) * dt_s; }
};

using Buffer = fmt::memory_buffer;

// Keysight's engineering notation: the value to the nanounit, the mantissa
// 1..999 with the decimals that keep that resolution, sign always shown:
// -998.000E-06, +31.000018E-03, +0.0E+00.
void engineering(Buffer& b, double x) {
  const double r = std::round(x * 1e9) / 1e9;
  if (r == 0) {
    fmt::format_to(std::back_inserter(b), "+0.0E+00");
    return;
  }
  int e = static_cast<int>(std::floor(std::log10(std::fabs(r)) / 3)) * 3;
  e = std::max(e, -9);
  int decimals = std::max(1, 9 + e);
  double m = r / std::pow(10.0, e);
  if (std::fabs(std::round(m * std::pow(10.0, decimals))) >= 1000 * std::pow(10.0, decimals)) {
    e += 3;
    decimals = std::max(1, 9 + e);
    m = r / std::pow(10.0, e);
  }
  fmt::format_to(std::back_inserter(b), "{:+.{}f}E{}{:02d}", m, decimals, e < 0 ? '-' : '+', std::abs(e));
}

class Dialect {
 public:
  virtual ~Dialect() = default;
  virtual void header(Buffer&, const Record&) {}
  virtual void row(Buffer& b, const Record& r, std::int64_t i, double v) = 0;
};

class TekTds final : public Dialect {
 public:
  void row(Buffer& b, const Record& r, std::int64_t i, double v) override {
    // The header sits in columns 1-3 of the first 18 rows, as the scope writes it.
    auto out = std::back_inserter(b);
    switch (i) {
      case 0: fmt::format_to(out, "Record Length,{:e},,", static_cast<double>(r.n)); break;
      case 1: fmt::format_to(out, "Sample Interval,{:e},,", r.dt_s); break;
      case 2: fmt::format_to(out, "Trigger Point,{:.12e},,", static_cast<double>(r.trigger)); break;
      case 6: fmt::format_to(out, "Source,CH1,,"); break;
      case 7: fmt::format_to(out, "Vertical Units,V,,"); break;
      case 8: fmt::format_to(out, "Vertical Scale,{:e},,", r.vscale); break;
      case 9: fmt::format_to(out, "Vertical Offset,{:e},,", r.voffset); break;
      case 10: fmt::format_to(out, "Horizontal Units,s,,"); break;
      case 11: fmt::format_to(out, "Horizontal Scale,{:e},,", static_cast<double>(r.n) * r.dt_s / 10); break;
      case 12: fmt::format_to(out, "Pt Fmt,Y,,"); break;
      case 13: fmt::format_to(out, "Yzero,{:e},,", 0.0); break;
      case 14: fmt::format_to(out, "Probe Atten,{:e},,", 1.0); break;
      case 15: fmt::format_to(out, "Model Number,TDS2014C,,"); break;
      case 16: fmt::format_to(out, "Serial Number,SERVOSCOPE,,"); break;
      case 17: fmt::format_to(out, "Firmware Version,FV:v24.26,,"); break;
      default: fmt::format_to(out, ",,,"); break;
    }
    fmt::format_to(out, "{:17.12f},{:10.5f},\r\n", r.time(i), v);
  }
};

class TekMdo final : public Dialect {
 public:
  void header(Buffer& b, const Record& r) override {
    fmt::format_to(std::back_inserter(b),
                   "Model,MDO3024\nFirmware Version,1.26\n\nWaveform Type,ANALOG\nPoint Format,Y\nHorizontal Units,s\n"
                   "Horizontal Scale,{:g}\nHorizontal Delay,{:g}\nSample Interval,{:g}\nRecord Length,{}\n"
                   "Gating,0.0% to 100.0%\nProbe Attenuation,1\nVertical Units,V\nVertical Offset,{:g}\n"
                   "Vertical Scale,{:g}\nVertical Position,0\n,\n,\n,\nLabel,\nTIME,CH1\n",
                   static_cast<double>(r.n) * r.dt_s / 10, r.time(0) + static_cast<double>(r.n) * r.dt_s / 2, r.dt_s,
                   r.n, r.voffset, r.vscale);
  }
  void row(Buffer& b, const Record& r, std::int64_t i, double v) override {
    fmt::format_to(std::back_inserter(b), "{:.5e},{:.4g}\n", r.time(i), v);
  }
};

class Rigol final : public Dialect {
 public:
  void header(Buffer& b, const Record& r) override {
    fmt::format_to(std::back_inserter(b), "X,CH1,Start,Increment,\nSequence,Volt,{:e},{:e}\n", r.time(0), r.dt_s);
  }
  void row(Buffer& b, const Record&, std::int64_t i, double v) override {
    fmt::format_to(std::back_inserter(b), "{},{:.2e},\n", i, v);
  }
};

class Siglent final : public Dialect {
 public:
  void header(Buffer& b, const Record& r) override {
    fmt::format_to(std::back_inserter(b),
                   "Record Length,Analog:{}\nSample Interval,CH1:{:.13f}\nVertical Units,CH1:V\nVertical Scale,CH1:{:g}\n"
                   "Vertical Offset,CH1:{:g}\nHorizontal Units,s\nHorizontal Scale,{:g}\nModel Number,SDS1202X-E\n"
                   "Serial Number,SERVOSCOPE\nSoftware Version,8.2.6.1.37R2\n\nSource,CH1\nSecond,Volt\n",
                   r.n, r.dt_s, r.vscale, r.voffset, static_cast<double>(r.n) * r.dt_s / 14);
  }
  void row(Buffer& b, const Record& r, std::int64_t i, double v) override {
    fmt::format_to(std::back_inserter(b), "{: .11f},{:.5f}\n", r.time(i), v);
  }
};

class Keysight final : public Dialect {
 public:
  void header(Buffer& b, const Record&) override { fmt::format_to(std::back_inserter(b), "x-axis,1\nsecond,Volt\n"); }
  void row(Buffer& b, const Record& r, std::int64_t i, double v) override {
    engineering(b, r.time(i));
    b.push_back(',');
    engineering(b, v);
    b.push_back('\n');
  }
};

class PicoScope final : public Dialect {
 public:
  void header(Buffer& b, const Record&) override { fmt::format_to(std::back_inserter(b), "Time,Channel A\n(ms),(V)\n\n"); }
  void row(Buffer& b, const Record& r, std::int64_t i, double v) override {
    fmt::format_to(std::back_inserter(b), "{:.8f},{:.8f}\n", r.time(i) * 1e3, v);
  }
};

class Generic final : public Dialect {
 public:
  explicit Generic(bool ltspice) : ltspice_(ltspice) {}
  void header(Buffer& b, const Record&) override {
    fmt::format_to(std::back_inserter(b), "{}", ltspice_ ? "time\tV(servo)\n" : "time,servo\n");
  }
  void row(Buffer& b, const Record& r, std::int64_t i, double v) override {
    if (ltspice_)
      fmt::format_to(std::back_inserter(b), "{:.9e}\t{:.6e}\n", r.time(i), v);
    else
      fmt::format_to(std::back_inserter(b), "{:.9e},{:.6g}\n", r.time(i), v);
  }

 private:
  bool ltspice_;
};

std::unique_ptr<Dialect> make_dialect(std::string_view d) {
  if (d == "tek-tds") return std::make_unique<TekTds>();
  if (d == "tek-mdo") return std::make_unique<TekMdo>();
  if (d == "rigol") return std::make_unique<Rigol>();
  if (d == "siglent") return std::make_unique<Siglent>();
  if (d == "keysight") return std::make_unique<Keysight>();
  if (d == "picoscope") return std::make_unique<PicoScope>();
  if (d == "ltspice") return std::make_unique<Generic>(true);
  return std::make_unique<Generic>(false);
}

// The smallest 1-2-5 volts/division that shows the signal in six divisions.
double auto_vscale(double amplitude) {
  for (double decade = 1e-3; decade < 1e4; decade *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (amplitude <= 6 * m * decade) return m * decade;
  return 1e4;
}

class ScopeCsvWriter final : public WaveWriter {
 public:
  explicit ScopeCsvWriter(std::string_view dialect) : dialect_(dialect), format_(find_wave_format(dialect)) {}

  WaveResult write(std::FILE* out, PulseTrain train, const WaveOptions& o) override {
    std::mt19937_64 rng(o.seed);
    add_jitter(train, o.jitter, rng);
    Record r;
    r.dt = o.sample_interval > 0 ? o.sample_interval : format_->default_interval;
    r.dt_s = seconds_from_femtos(r.dt);
    const double amplitude = std::fabs(o.high - o.low);
    r.vscale = o.vscale > 0 ? o.vscale : auto_vscale(amplitude);
    r.voffset = 0;
    // The record: from 0 by default, time 0 at the trigger (the first rising edge).
    const Femtos trig = train.pulses.empty() ? 0 : train.pulses.front().rise;
    Femtos start = 0;
    r.n = o.record_length > 0 ? o.record_length : train.end / r.dt + 1;
    if (r.n > kMaxSamples)
      throw std::invalid_argument(fmt::format("{} samples is more than a scope records ({} at most): give a longer "
                                              "--sample-interval or a --record-length", r.n, kMaxSamples));
    if (o.trigger_position >= 0) {
      r.trigger = std::llround(o.trigger_position * static_cast<double>(r.n));
      start = trig - r.trigger * r.dt;
    } else {
      r.trigger = (trig + r.dt / 2) / r.dt;
    }
    // 8 bits over 10.24 divisions around the signal's middle: steps of a
    // twenty-fifth of a division (the TDS's 25 levels a division).
    const double step = r.vscale / 25;
    const double centre = (o.low + o.high) / 2 + o.offset;
    const double lo_clip = centre - 128 * step, hi_clip = centre + 127 * step;
    std::normal_distribution<double> noise(0.0, o.noise >= 0 ? o.noise : 0.01 * amplitude);

    auto d = make_dialect(dialect_);
    AnalogModel model(train, o, r.dt_s);
    Buffer b;
    d->header(b, r);
    for (std::int64_t i = 0; i < r.n; ++i) {
      double v = model.at(start + i * r.dt) + noise(rng);
      v = std::clamp(std::round((v - centre) / step) * step + centre, lo_clip, hi_clip);
      d->row(b, r, i, v);
      if (b.size() > (1u << 16)) {
        std::fwrite(b.data(), 1, b.size(), out);
        b.clear();
      }
    }
    std::fwrite(b.data(), 1, b.size(), out);

    // The truth: the pulses the record holds whole, in the file's time (the trigger at 0).
    const Femtos last = start + (r.n - 1) * r.dt;
    std::erase_if(train.pulses, [&](const PlannedPulse& p) { return p.rise <= start || p.fall >= last; });
    const Femtos shift = start + r.trigger * r.dt;
    for (auto& p : train.pulses) {
      p.rise -= shift;
      p.fall -= shift;
    }
    for (auto& s : train.states) s.time -= shift;
    train.end -= shift;
    WaveResult res;
    res.truth = std::move(train);
    res.resolution = r.dt;
    res.rows = static_cast<std::uint64_t>(r.n);
    return res;
  }

 private:
  std::string dialect_;
  const WaveFormat* format_;
};

}  // namespace

std::unique_ptr<WaveWriter> make_scope_csv_writer(std::string_view dialect) {
  return std::make_unique<ScopeCsvWriter>(dialect);
}

}  // namespace servoscope
