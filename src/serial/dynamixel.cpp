#include "servoscope/serial/dynamixel.hpp"

#include <fmt/format.h>

namespace servoscope::dxl {

std::string_view instruction_name(std::uint8_t code) {
  switch (code) {
    case ping: return "PING";
    case read: return "READ";
    case write: return "WRITE";
    case reg_write: return "REG_WRITE";
    case action: return "ACTION";
    case reset: return "RESET";
    case sync_write: return "SYNC_WRITE";
    case bulk_read: return "BULK_READ";
    default: return "";
  }
}

std::string_view register_name(std::uint8_t address) {
  switch (address) {
    case 3: return "ID";
    case 4: return "Baud Rate";
    case return_delay: return "Return Delay Time";
    case cw_limit: return "CW Angle Limit";
    case ccw_limit: return "CCW Angle Limit";
    case torque_enable: return "Torque Enable";
    case goal_position: return "Goal Position";
    case moving_speed: return "Moving Speed";
    case present_position: return "Present Position";
    default: return "";
  }
}

int register_size(std::uint8_t address) {
  switch (address) {
    case cw_limit: case ccw_limit: case goal_position: case moving_speed: case present_position: return 2;
    default: return 1;
  }
}

std::string error_names(std::uint8_t error) {
  // bit 1 is the angle limit (the Protocol 1.0 table and the SDK; the
  // Goal Position paragraph's "0x01" is the e-Manual's slip, docs/dynamixel.md)
  static constexpr std::string_view names[] = {"input voltage", "angle limit", "overheating", "range",
                                               "checksum", "overload", "instruction", "bit 7"};
  std::string out;
  for (int i = 0; i < 8; ++i)
    if (error & (1u << i)) {
      if (!out.empty()) out += ", ";
      out += names[i];
    }
  return out;
}

std::uint8_t checksum(std::uint8_t id, std::uint8_t length, std::uint8_t code, std::span<const std::uint8_t> params) {
  unsigned sum = id + length + code;
  for (const auto b : params) sum += b;
  return static_cast<std::uint8_t>(~sum & 0xFFu);
}

std::string_view problem_name(Packet::Problem p) {
  switch (p) {
    case Packet::Problem::none: return "";
    case Packet::Problem::checksum: return "checksum";
    case Packet::Problem::truncated: return "truncated";
    case Packet::Problem::malformed: return "malformed";
    case Packet::Problem::garbled: return "garbled";
  }
  return "";
}

void PacketParser::reset() {
  state_ = State::header1;
  pending_.clear();
  p_ = Packet{};
  garbled_ = false;
}

void PacketParser::emit(Packet::Problem problem, std::string why) {
  p_.problem = problem;
  p_.why = std::move(why);
  const bool answers = o_.direction ? o_.direction == 2
                                    : asked_ && asked_->id == p_.id && p_.start - asked_->end <= o_.response_window &&
                                          p_.length == asked_->answer_length;
  if (o_.direction == 2) {  // a line of statuses: which READ it answers is the other line's to say
    p_.status = true;
    p_.read_address = -1;
  } else if (answers) {
    p_.status = true;
    p_.read_address = asked_->read_address;
    asked_.reset();
  } else if (p_.ok() && p_.id != kBroadcast && p_.code != sync_write) {
    const bool is_read = p_.code == read && p_.params.size() == 2;
    asked_ = Asked{p_.id, p_.end, is_read ? p_.params[0] : -1, is_read ? 2u + p_.params[1] : 2u};
  } else {
    asked_.reset();
  }
  if (!p_.status && p_.problem == Packet::Problem::none) {
    if (auto m = ServoModel::misfit(p_); !m.empty()) {
      p_.problem = Packet::Problem::malformed;
      p_.why = std::move(m);
    }
  }
  sink_.on_packet(p_);
  reset();
}

void PacketParser::on_byte(const UartByte& b) {
  if (state_ != State::header1 && o_.gap > 0 && b.start - last_end_ > o_.gap) {
    if (state_ == State::header2)
      sink_.on_stray(pending_.front());
    else
      emit(Packet::Problem::truncated,
           fmt::format("{} of its {} bytes came before a pause", p_.bytes, p_.length + 4u));
    reset();
  }
  last_end_ = b.end;
  switch (state_) {
    case State::header1:
      if (b.value == 0xFF) {
        pending_.assign(1, b);
        state_ = State::header2;
      } else {
        sink_.on_stray(b);
      }
      return;
    case State::header2:
      if (b.value == 0xFF) {
        pending_.push_back(b);
        state_ = State::id;
      } else {
        sink_.on_stray(pending_.front());
        sink_.on_stray(b);
        reset();
      }
      return;
    case State::id:
      if (b.value == 0xFF) {  // a third 0xFF: the first was no header
        sink_.on_stray(pending_.front());
        pending_.erase(pending_.begin());
        pending_.push_back(b);
        return;
      }
      p_.start = pending_.front().start;
      p_.line = pending_.front().line;
      p_.bytes = 3;
      garbled_ = pending_[0].framing_error || pending_[1].framing_error || b.framing_error;
      p_.id = b.value;
      p_.end = b.end;
      state_ = State::length;
      return;
    default:
      break;
  }
  ++p_.bytes;
  p_.end = b.end;
  garbled_ = garbled_ || b.framing_error;
  if (state_ == State::length) {
    p_.length = b.value;
    if (p_.length < 2) {
      emit(Packet::Problem::malformed, fmt::format("LENGTH {}: a packet has at least 2 (its instruction or error, and the checksum)", p_.length));
      return;
    }
    state_ = State::body;
    return;
  }
  const std::size_t body = p_.bytes - 4;  // bytes after LENGTH, this one included
  if (body == 1) {
    p_.code = b.value;
  } else if (body < p_.length) {
    p_.params.push_back(b.value);
  } else {
    p_.checksum = b.value;
    p_.expected = checksum(p_.id, p_.length, p_.code, p_.params);
    if (garbled_)
      emit(Packet::Problem::garbled, "a byte's stop bit was low: two drivers on the line at once, or a wrong baud");
    else if (p_.checksum != p_.expected)
      emit(Packet::Problem::checksum, fmt::format("checksum 0x{:02X}, its bytes give 0x{:02X}", p_.checksum, p_.expected));
    else
      emit(Packet::Problem::none, "");
  }
}

void PacketParser::finish() {
  if (state_ == State::header2) {
    sink_.on_stray(pending_.front());
  } else if (state_ != State::header1) {
    emit(Packet::Problem::truncated,
         fmt::format("{} of its {} bytes came before the capture ends", p_.bytes, p_.length + 4u));
  }
  reset();
}

std::string ServoModel::misfit(const Packet& p) {
  const std::size_t n = p.params.size();
  switch (p.code) {
    case ping: case action: case reset:
      return n == 0 ? "" : fmt::format("{} takes no parameters, it has {}", instruction_name(p.code), n);
    case read:
      return n == 2 ? "" : fmt::format("READ takes an address and a count, it has {} parameters", n);
    case write: case reg_write:
      return n >= 2 ? "" : fmt::format("{} takes an address and at least one byte, it has {} parameters", instruction_name(p.code), n);
    case sync_write: {
      if (n < 2 || p.params[1] == 0) return "SYNC_WRITE takes an address, a length and per servo its ID and data";
      const std::size_t group = p.params[1] + 1u;
      return (n - 2) % group == 0 && n > 2 ? ""
             : fmt::format("SYNC_WRITE's {} bytes after the address and length are no whole number of {}-byte groups",
                           n - 2, group);
    }
    case bulk_read:
      return n >= 1 && (n - 1) % 3 == 0 ? "" : "BULK_READ takes 0x00 and per servo its length, ID and address";
    default:
      return fmt::format("instruction 0x{:02X} is not in Protocol 1.0", p.code);
  }
}

std::optional<int> reported_position(const Packet& p) {
  if (!p.ok() || !p.status || p.read_address < 0 || p.read_address > present_position ||
      p.read_address + p.params.size() < present_position + 2u)
    return std::nullopt;
  const std::size_t at = present_position - static_cast<std::size_t>(p.read_address);
  return p.params[at] | (p.params[at + 1] << 8);
}

namespace {
// The goal position in the bytes `data` written from `address`, if they cover it.
std::optional<int> goal_in(std::uint8_t address, std::span<const std::uint8_t> data) {
  if (address > goal_position || address + data.size() < goal_position + 2u) return std::nullopt;
  const std::size_t at = goal_position - address;
  return data[at] | (data[at + 1] << 8);
}
}  // namespace

void ServoModel::apply(const Packet& p, std::vector<GoalWrite>& out) {
  if (!p.ok() || p.status) return;
  const std::span<const std::uint8_t> params(p.params);
  switch (p.code) {
    case write:
      if (auto g = goal_in(params[0], params.subspan(1))) out.push_back({p.end, p.id, *g, p.line});
      break;
    case reg_write:
      if (p.id < registered_.size())
        if (auto g = goal_in(params[0], params.subspan(1))) registered_[p.id] = *g;
      break;
    case action:
      for (std::size_t id = 0; id < registered_.size(); ++id)
        if (registered_[id] && (p.id == kBroadcast || p.id == id)) {
          out.push_back({p.end, static_cast<std::uint8_t>(id), *registered_[id], p.line});
          registered_[id].reset();
        }
      break;
    case sync_write: {
      const std::size_t len = params[1];
      for (std::size_t at = 2; at + len + 1 <= params.size(); at += len + 1)
        if (auto g = goal_in(params[0], params.subspan(at + 1, len))) out.push_back({p.end, params[at], *g, p.line});
      break;
    }
    default:
      break;
  }
}

}  // namespace servoscope::dxl
