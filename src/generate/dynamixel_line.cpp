#include "servoscope/generate/dynamixel_line.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/generate/vcd_writer.hpp"
#include "servoscope/serial/dynamixel.hpp"

namespace servoscope {

namespace {

std::uint8_t checksum_of(const std::vector<std::uint8_t>& b) {  // b: FF FF ID LEN CODE PARAM…
  unsigned sum = 0;
  for (std::size_t i = 2; i < b.size(); ++i) sum += b[i];
  return static_cast<std::uint8_t>(~sum & 0xFFu);
}

int goal_of(const Segment& s, const Spec& spec) {
  int pos = 0;
  switch (s.kind) {
    case Segment::Kind::angle:
      if (s.angle_deg < 0 || s.angle_deg > spec.dynamixel->positions.max_deg)
        throw InputError(s.at, fmt::format("angle {}° is outside the servo's 0..{}°", s.angle_deg,
                                           spec.dynamixel->positions.max_deg));
      pos = spec.dynamixel->positions.units_of(s.angle_deg);
      break;
    case Segment::Kind::state: {
      const StateSpec* st = spec.state(s.state);
      if (!st) throw InputError(s.at, fmt::format("the spec has no [[state]] {}", s.state));
      pos = st->position;
      break;
    }
    case Segment::Kind::width:
      throw InputError(s.at, "a Dynamixel servo takes goal positions, not pulse widths: give angle= or state=");
    case Segment::Kind::off:
      return -1;
  }
  return pos;  // a goal outside the limits is drawn as asked: the checker is to find it
}

}  // namespace

DynamixelPlan plan_dynamixel(const Schedule& schedule, const Spec& spec, const DynamixelImpairments& impair,
                             Femtos period, bool read_present, bool two_lines) {
  if (!spec.dynamixel) throw InputError({spec.path, 0, 0}, "the spec has no [dynamixel] table");
  const auto& d = *spec.dynamixel;
  DynamixelPlan plan;
  plan.baud = d.baud * (1 + impair.baud_error);
  const double bit_fs = 1e15 / plan.baud;
  const Femtos frame = period > 0 ? period : d.update_nominal;
  Femtos t0 = kLeadIn, seg_end = kLeadIn;
  int update = 0, last_state = -1;
  std::vector<PlannedPacket> later;  // a READ and its answer, after the update's status
  auto end_of = [&](const PlannedPacket& p) {
    return p.start + static_cast<Femtos>(std::llround(static_cast<double>(p.bytes.size()) * 10 * 1e15 / plan.baud));
  };
  auto flush_later = [&] {
    // a slow line's update may still be busy 2 ms in: the READ waits 100 µs past it
    if (!later.empty() && !plan.packets.empty()) {
      const Femtos shift = std::max<Femtos>(0, end_of(plan.packets.back()) + 100'000'000'000 - later[0].start);
      for (auto& p : later) p.start += shift;
    }
    for (auto& p : later) plan.packets.push_back(std::move(p));
    later.clear();
  };
  for (const auto& s : schedule) {
    seg_end += s.duration;
    const int goal = goal_of(s, spec);
    const int state = s.kind == Segment::Kind::state ? s.state : 0;
    if (state != last_state) {
      plan.states.push_back({t0, state});
      last_state = state;
    }
    for (; t0 < seg_end; t0 += frame, ++update) {
      if (goal < 0) continue;
      PlannedPacket w;
      w.start = t0;
      w.bytes = {0xFF, 0xFF, static_cast<std::uint8_t>(d.id), 0x05, 0x03, 0x1E, static_cast<std::uint8_t>(goal & 0xFF),
                 static_cast<std::uint8_t>(goal >> 8)};
      w.bytes.push_back(checksum_of(w.bytes));
      if (update == impair.bad_checksum) {
        w.bytes.back() ^= 0x5A;
        w.corrupt = true;
      }
      w.state = state;
      w.goal = goal;
      const Femtos w_end = w.start + static_cast<Femtos>(std::llround(w.bytes.size() * 10 * bit_fs));
      const bool answered = d.status && update != impair.drop_status && !w.corrupt;  // no answer to a bad packet
      plan.packets.push_back(std::move(w));
      if (read_present) {
        PlannedPacket rd;
        rd.start = t0 + 2'000'000'000'000;
        rd.bytes = {0xFF, 0xFF, static_cast<std::uint8_t>(d.id), 0x04, 0x02, 0x24, 0x02};
        rd.bytes.push_back(checksum_of(rd.bytes));
        rd.state = state;
        PlannedPacket answer;
        answer.start = rd.start + static_cast<Femtos>(std::llround(rd.bytes.size() * 10 * bit_fs)) + d.return_delay;
        answer.bytes = {0xFF, 0xFF, static_cast<std::uint8_t>(d.id), 0x04, 0x00, static_cast<std::uint8_t>(goal & 0xFF),
                        static_cast<std::uint8_t>(goal >> 8)};
        answer.bytes.push_back(checksum_of(answer.bytes));
        answer.status = true;
        answer.state = state;
        answer.goal = goal;
        // after this update's own status, in time order
        later.push_back(std::move(rd));
        if (d.status) later.push_back(std::move(answer));
      }
      if (!answered) {
        flush_later();
        continue;
      }
      PlannedPacket st;
      st.start = w_end + d.return_delay;
      st.bytes = {0xFF, 0xFF, static_cast<std::uint8_t>(d.id), 0x02, 0x00};
      st.bytes.push_back(checksum_of(st.bytes));
      st.status = true;
      st.state = state;
      plan.packets.push_back(st);
      if (update == impair.collision && two_lines) {
        // each side on its own line: the servo talks over the end of the instruction
        plan.packets.back().start = w_end - static_cast<Femtos>(std::llround(3.3 * bit_fs));
        plan.packets.back().corrupt = true;
      } else if (update == impair.collision) {
        // a second servo with the same ID answers 3.3 bits later: on the
        // wired line either one's low wins, and stop bits land on data bits
        PlannedPacket twin = st;
        twin.start += static_cast<Femtos>(std::llround(3.3 * bit_fs));
        twin.corrupt = plan.packets.back().corrupt = true;
        plan.packets.push_back(twin);
      }
      flush_later();
    }
  }
  // the schedule's end, or the last packet's if it runs past it, and 1 ms of idle line
  Femtos last = seg_end;
  for (const auto& p : plan.packets) last = std::max(last, end_of(p));
  plan.end = last + 1'000'000'000'000;
  return plan;
}

PulseTrain draw_line(const DynamixelPlan& plan, int lane) {
  const double bit_fs = 1e15 / plan.baud;
  // the low stretches of every transmission, then merged (low wins)
  std::vector<std::pair<Femtos, Femtos>> low;
  for (const auto& p : plan.packets) {
    if (lane >= 0 && p.status != (lane == 1)) continue;
    for (std::size_t i = 0; i < p.bytes.size(); ++i) {
      const double byte0 = static_cast<double>(p.start) + static_cast<double>(i) * 10 * bit_fs;
      auto at = [&](int bit) { return static_cast<Femtos>(std::llround(byte0 + bit * bit_fs)); };
      int run = 0;  // start bit: low
      for (int bit = 1; bit <= 9; ++bit) {
        const bool one = bit == 9 || ((p.bytes[i] >> (bit - 1)) & 1u);
        if (one) {
          if (run >= 0) low.emplace_back(at(run), at(bit));
          run = -1;
        } else if (run < 0) {
          run = bit;
        }
      }
    }
  }
  std::sort(low.begin(), low.end());
  PulseTrain train;
  train.period = 0;
  train.end = plan.end;
  train.states = plan.states;
  Femtos high_from = 100'000'000'000;  // the line rises 100 µs in
  for (std::size_t i = 0; i < low.size();) {
    Femtos a = low[i].first, b = low[i].second;
    for (++i; i < low.size() && low[i].first <= b; ++i) b = std::max(b, low[i].second);
    train.pulses.push_back({high_from, a, 0});
    high_from = b;
  }
  train.pulses.push_back({high_from, plan.end, 0});  // released at the end: no stop bit follows, no byte
  return train;
}

void write_two_line_vcd(std::FILE* out, const DynamixelPlan& plan, const std::string& tx, const std::string& rx,
                        const std::string& state) {
  constexpr Femtos grid = 1'000'000;  // 1 ns
  std::vector<VcdWriter::Signal> sigs{{tx, 1}, {rx, 1}};
  if (!state.empty()) sigs.push_back({state, 8});
  VcdWriter w(out, Timescale{grid}, sigs, "generated by servoscope generate (a Dynamixel bus, each side on its own line)");
  struct Event {
    Tick t;
    std::size_t signal;
    std::uint64_t v;
  };
  std::vector<Event> events{{0, 0, 0}, {0, 1, 0}};
  for (int lane = 0; lane < 2; ++lane)
    for (const auto& p : draw_line(plan, lane).pulses) {
      events.push_back({p.rise / grid, static_cast<std::size_t>(lane), 1});
      events.push_back({p.fall / grid, static_cast<std::size_t>(lane), 0});
    }
  if (!state.empty())
    for (const auto& c : plan.states) events.push_back({c.time / grid, 2, static_cast<std::uint64_t>(c.state)});
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  for (const auto& e : events) w.change(e.t, e.signal, Value{e.v, true});
  w.finish(plan.end / grid);
}

}  // namespace servoscope
