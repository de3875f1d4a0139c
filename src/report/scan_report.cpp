// `servoscope scan`: one line (or JSON object) a channel.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "servoscope/base/text.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope {
namespace {

double mean_seconds(const ScanResult& r, const DurationStats& d) { return d.mean() * r.timescale.tick_seconds(); }

std::string ms_range(const ScanResult& r, const DurationStats& d) {
  if (d.count() == 0) return "-";
  const double res = r.timescale.tick_seconds();
  if (d.min() == d.max()) return format_duration(r.timescale.seconds(d.min()), res);
  return format_duration(r.timescale.seconds(d.min()), res) + " … " + format_duration(r.timescale.seconds(d.max()), res);
}

}  // namespace

void write_scan_text(std::ostream& out, const ScanResult& r) {
  out << fmt::format("{}: {}, {} channels, {} captured\n", r.file, r.format, r.channels.size(),
                     format_duration(r.timescale.seconds(r.end - r.start), r.timescale.tick_seconds()));
  out << fmt::format("  {:<28} {:<7} {:>8} {:>11} {:>27} {:>8}  {}\n", "channel (for --signal)", "type", "pulses",
                     "frequency", "width", "duty", "servo?");
  std::size_t servos = 0;
  for (const ChannelScan& c : r.channels) {
    const bool periodic = c.period.count() > 0 && c.period.mean() > 0;
    const std::string freq = periodic ? fmt::format("{:.5g} Hz", 1 / mean_seconds(r, c.period)) : "-";
    const std::string duty =
        periodic ? fmt::format("{:.2f} %", 100 * c.width.mean() / c.period.mean()) : "-";
    servos += c.servo;
    out << fmt::format("  {:<28} {:<7} {:>8} {:>11} {:>27} {:>8}  {}\n", valid_utf8(c.name), c.type, c.width.count(),
                       freq, ms_range(r, c.width), duty, c.servo ? "yes" : c.why == "not scanned" ? "not scanned" : "no");
  }
  out << fmt::format("{} of {} channels look like a servo signal\n", servos, r.channels.size());
  for (const ChannelScan& c : r.channels)
    if (c.serial_baud > 0)
      out << fmt::format("  {} looks like a {:.0f} bd serial line (its shortest pulse is one bit): servoscope decode {} "
                         "--signal '{}' --baud {:.0f}\n",
                         valid_utf8(c.name), c.serial_baud, r.file, valid_utf8(c.name), c.serial_baud);
}

std::string json_scan(const ScanResult& r) {
  using nlohmann::json;
  json channels = json::array();
  for (const ChannelScan& c : r.channels) {
    auto stats = [&](const DurationStats& d) {
      if (d.count() == 0) return json{{"count", 0}, {"min", nullptr}, {"mean", nullptr}, {"max", nullptr}};
      return json{{"count", d.count()},
                  {"min", r.timescale.seconds(d.min())},
                  {"mean", mean_seconds(r, d)},
                  {"max", r.timescale.seconds(d.max())}};
    };
    const bool periodic = c.period.count() > 0 && c.period.mean() > 0;
    channels.push_back({{"signal", valid_utf8(c.name)},
                        {"type", valid_utf8(c.type)},
                        {"pulses", c.width.count()},
                        {"width_s", stats(c.width)},
                        {"period_s", stats(c.period)},
                        {"frequency_hz", periodic ? json(1 / mean_seconds(r, c.period)) : json(nullptr)},
                        {"duty", periodic ? json(c.width.mean() / c.period.mean()) : json(nullptr)},
                        {"servo", c.servo},
                        {"summary", valid_utf8(c.why)}});
  }
  json j{{"file", valid_utf8(r.file)},
         {"format", r.format},
         {"start_s", r.timescale.seconds(r.start)},
         {"end_s", r.timescale.seconds(r.end)},
         {"channels", channels}};
  return j.dump(2);
}

}  // namespace servoscope
