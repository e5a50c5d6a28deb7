#include "teleop/dynamixel/simulated_chain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace teleop::dynamixel {

namespace x = xseries;

namespace {
void put_table(std::uint8_t* table, x::Field f, std::uint32_t v) {
  for (std::uint16_t i = 0; i < f.size; ++i) {
    table[f.address + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
  }
}
std::uint32_t get_table(const std::uint8_t* table, x::Field f) {
  std::uint32_t v = 0;
  for (std::uint16_t i = 0; i < f.size; ++i) v |= static_cast<std::uint32_t>(table[f.address + i]) << (8 * i);
  return v;
}
bool covers(std::uint16_t address, std::uint16_t length, x::Field f) {
  return address <= f.address && address + length >= f.address + f.size;
}
bool overlaps(std::uint16_t address, std::size_t length, x::Field f) {
  return address < f.address + f.size && f.address < address + length;
}
}  // namespace

SimulatedChain::SimulatedChain(std::vector<SimServoSpec> servos, SimChainOptions options)
    : options_(options) {
  for (const SimServoSpec& spec : servos) {
    Servo s;
    s.spec = spec;
    s.position = spec.position_ticks;
    put_table(s.table, x::kModelNumber, spec.model);
    put_table(s.table, x::kFirmwareVersion, 52);
    put_table(s.table, x::kId, spec.id);
    put_table(s.table, x::kBaudRate, 1);
    put_table(s.table, x::kReturnDelayTime, 250);
    put_table(s.table, x::kOperatingMode, x::kModePosition);
    put_table(s.table, x::kCurrentLimit, 2352);
    put_table(s.table, x::kMaxPositionLimit, static_cast<std::uint32_t>(spec.max_position_ticks));
    put_table(s.table, x::kMinPositionLimit, static_cast<std::uint32_t>(spec.min_position_ticks));
    put_table(s.table, x::kStatusReturnLevel, 2);
    put_table(s.table, x::kGoalPosition, static_cast<std::uint32_t>(spec.position_ticks));
    sync_table(s);
    servos_.push_back(s);
  }
}

SimulatedChain::Servo* SimulatedChain::find(std::uint8_t id) {
  for (Servo& s : servos_) {
    if (s.spec.id == id) return &s;
  }
  return nullptr;
}
const SimulatedChain::Servo* SimulatedChain::find(std::uint8_t id) const {
  return const_cast<SimulatedChain*>(this)->find(id);
}

void SimulatedChain::sync_table(Servo& s) {
  const auto present = static_cast<std::int32_t>(std::lround(s.position));
  put_table(s.table, x::kPresentPosition, static_cast<std::uint32_t>(present));
  const auto goal = static_cast<std::int32_t>(get_table(s.table, x::kGoalPosition));
  const bool torque = s.table[x::kTorqueEnable.address] != 0;
  // A current that grows with the position error, as a P controller's would (mA, signed).
  const int current = torque ? std::clamp((goal - present) * 2, -1750, 1750) : 0;
  put_table(s.table, x::kPresentCurrent, static_cast<std::uint16_t>(static_cast<std::int16_t>(current)));
  put_table(s.table, x::kPresentInputVoltage, 50);
  put_table(s.table, x::kPresentTemperature, 31);
}

void SimulatedChain::advance(std::int64_t now_ns) {
  if (last_ns_ < 0) last_ns_ = now_ns;
  const double dt_s = static_cast<double>(std::max<std::int64_t>(0, now_ns - last_ns_)) * 1e-9;
  last_ns_ = std::max(last_ns_, now_ns);
  for (Servo& s : servos_) {
    if (s.table[x::kTorqueEnable.address] != 0 && dt_s > 0) {
      const double goal = static_cast<std::int32_t>(get_table(s.table, x::kGoalPosition));
      const double tau_s = options_.time_constant_ms * 1e-3;
      double step = tau_s > 0 ? (goal - s.position) * (1.0 - std::exp(-dt_s / tau_s)) : goal - s.position;
      const double max_step = options_.max_speed_ticks_s * dt_s;
      step = std::clamp(step, -max_step, max_step);
      s.position += step;
    }
    sync_table(s);
  }
}

void SimulatedChain::set_silent(std::uint8_t id, bool silent) {
  if (Servo* s = find(id)) s->silent = silent;
}
void SimulatedChain::set_corrupt_crc(std::uint8_t id, bool corrupt) {
  if (Servo* s = find(id)) s->corrupt_crc = corrupt;
}
void SimulatedChain::set_answer_as(std::uint8_t id, std::optional<std::uint8_t> as) {
  if (Servo* s = find(id)) s->answer_as = as;
}
void SimulatedChain::set_torn(std::uint8_t id, std::size_t keep) {
  if (Servo* s = find(id)) s->torn_keep = keep;
}
void SimulatedChain::set_status_error(std::uint8_t id, StatusError e) {
  if (Servo* s = find(id)) s->forced_error = e;
}
void SimulatedChain::set_babble(std::size_t per_reply, std::uint8_t stray_id) {
  babble_ = per_reply;
  stray_id_ = stray_id;
}
void SimulatedChain::set_hardware_error(std::uint8_t id, std::uint8_t bits) {
  Servo* s = find(id);
  if (!s) return;
  s->table[x::kHardwareErrorStatus.address] = bits;
  if (bits != 0) s->table[x::kTorqueEnable.address] = 0;  // the servo's shutdown
}

void SimulatedChain::power_cycle(std::int32_t moved_ticks) {
  for (Servo& s : servos_) {
    s.position = std::clamp(s.position + moved_ticks, 0.0, 4095.0);
    s.table[x::kTorqueEnable.address] = 0;
    s.table[x::kHardwareErrorStatus.address] = 0;
    put_table(s.table, x::kGoalPosition, static_cast<std::uint32_t>(std::lround(s.position)));
    s.position_read = false;
    sync_table(s);
  }
  reader_.clear();
}

void SimulatedChain::new_session() {
  for (Servo& s : servos_) s.position_read = false;
  reader_.clear();
}

std::optional<SimulatedChain::ServoState> SimulatedChain::servo(std::uint8_t id) const {
  const Servo* s = find(id);
  if (!s) return std::nullopt;
  ServoState st;
  st.id = id;
  st.position_ticks = s->position;
  st.goal_ticks = static_cast<std::int32_t>(get_table(s->table, x::kGoalPosition));
  st.torque = s->table[x::kTorqueEnable.address] != 0;
  st.position_read = s->position_read;
  st.hardware_error = s->table[x::kHardwareErrorStatus.address];
  st.goals_written = s->goals_written;
  return st;
}

std::optional<std::uint32_t> SimulatedChain::register_value(std::uint8_t id, x::Field f) const {
  const Servo* s = find(id);
  if (!s) return std::nullopt;
  return get_table(s->table, f);
}

std::vector<std::uint8_t> SimulatedChain::ids() const {
  std::vector<std::uint8_t> out;
  for (const Servo& s : servos_) out.push_back(s.spec.id);
  return out;
}

std::uint8_t SimulatedChain::error_byte(const Servo& s, StatusError e) const {
  std::uint8_t b = static_cast<std::uint8_t>(e);
  if (s.table[x::kHardwareErrorStatus.address] != 0) b |= kAlertBit;
  return b;
}

void SimulatedChain::status(Bytes& out, const Servo& s, StatusError e,
                            std::span<const std::uint8_t> params) const {
  if (s.silent) return;
  for (std::size_t i = 0; i < babble_; ++i) {
    const std::uint8_t position[4] = {0x00, 0x08, 0x00, 0x00};
    const Bytes stray = encode_status(stray_id_, 0, position);
    out.insert(out.end(), stray.begin(), stray.end());
  }
  const StatusError sent = s.forced_error != StatusError::kNone ? s.forced_error : e;
  Bytes p = encode_status(s.answer_as.value_or(s.spec.id), error_byte(s, sent), params);
  if (s.corrupt_crc) p.back() ^= 0x5A;
  if (s.torn_keep > 0 && s.torn_keep < p.size()) p.resize(s.torn_keep);
  out.insert(out.end(), p.begin(), p.end());
}

void SimulatedChain::note_read(Servo& s, std::uint16_t address, std::uint16_t length) {
  if (!s.silent && covers(address, length, x::kPresentPosition)) s.position_read = true;
}

StatusError SimulatedChain::apply_write(Servo& s, std::uint16_t address,
                                        std::span<const std::uint8_t> data) {
  if (address + data.size() > sizeof s.table) return StatusError::kAccessError;
  const bool torque = s.table[x::kTorqueEnable.address] != 0;
  // Writable here: Return Delay Time, Operating Mode, Current Limit (EEPROM: torque off),
  // Torque Enable, LED, Goal Current, Goal Position; the rest reads only.
  const bool eeprom = overlaps(address, data.size(), x::kReturnDelayTime) ||
                      overlaps(address, data.size(), x::kOperatingMode) ||
                      overlaps(address, data.size(), x::kCurrentLimit);
  if (eeprom && torque) return StatusError::kAccessError;
  const bool writable = eeprom || overlaps(address, data.size(), x::kTorqueEnable) ||
                        overlaps(address, data.size(), {65, 1}) ||
                        overlaps(address, data.size(), x::kGoalCurrent) ||
                        overlaps(address, data.size(), x::kGoalPosition);
  if (!writable) return StatusError::kAccessError;
  if (overlaps(address, data.size(), x::kGoalPosition)) {
    if (!covers(address, static_cast<std::uint16_t>(data.size()), x::kGoalPosition)) {
      return StatusError::kDataLengthError;
    }
    const auto goal = static_cast<std::int32_t>(
        get_u32(data, x::kGoalPosition.address - address));
    ++s.goals_written;
    if (!s.position_read) ++violations_.goal_before_read;
    const auto lo = static_cast<std::int32_t>(get_table(s.table, x::kMinPositionLimit));
    const auto hi = static_cast<std::int32_t>(get_table(s.table, x::kMaxPositionLimit));
    if (goal < lo || goal > hi) {
      ++violations_.goal_outside_limits;
      return StatusError::kDataLimitError;  // the servo keeps its goal
    }
    if (torque || (address <= x::kTorqueEnable.address &&
                   address + data.size() > x::kTorqueEnable.address &&
                   data[x::kTorqueEnable.address - address] != 0)) {
      const auto present = static_cast<std::int32_t>(std::lround(s.position));
      violations_.max_goal_step_ticks =
          std::max(violations_.max_goal_step_ticks, std::abs(goal - present));
    }
    if (goal_observer_) goal_observer_(s.spec.id, goal, receive_ns_);
  }
  if (overlaps(address, data.size(), x::kTorqueEnable)) {
    const std::uint8_t on = data[x::kTorqueEnable.address - address];
    if (on != 0 && s.table[x::kHardwareErrorStatus.address] != 0) return StatusError::kResultFail;
    if (on != 0 && !torque) {
      if (!s.position_read) ++violations_.torque_before_read;
      const auto goal = static_cast<std::int32_t>(get_table(s.table, x::kGoalPosition));
      const auto present = static_cast<std::int32_t>(std::lround(s.position));
      violations_.max_goal_step_ticks =
          std::max(violations_.max_goal_step_ticks, std::abs(goal - present));
    }
  }
  std::copy(data.begin(), data.end(), s.table + address);
  return StatusError::kNone;
}

void SimulatedChain::handle(const Packet& p, Bytes& out) {
  const auto inst = static_cast<Instruction>(p.instruction);
  const bool broadcast = p.id == kBroadcastId;
  switch (inst) {
    case Instruction::kPing: {
      for (Servo& s : servos_) {
        if (broadcast || s.spec.id == p.id) {
          const std::uint8_t params[3] = {s.table[0], s.table[1], s.table[x::kFirmwareVersion.address]};
          status(out, s, StatusError::kNone, params);
        }
      }
      return;
    }
    case Instruction::kRead: {
      Servo* s = find(p.id);
      if (!s || p.params.size() != 4) return;
      const std::uint16_t address = get_u16(p.params, 0);
      const std::uint16_t length = get_u16(p.params, 2);
      if (address + length > sizeof s->table) {
        status(out, *s, StatusError::kAccessError, {});
        return;
      }
      note_read(*s, address, length);
      status(out, *s, StatusError::kNone, std::span<const std::uint8_t>(s->table + address, length));
      return;
    }
    case Instruction::kWrite: {
      Servo* s = find(p.id);
      if (!s || p.params.size() < 3) return;
      const std::uint16_t address = get_u16(p.params, 0);
      const StatusError e =
          apply_write(*s, address, std::span<const std::uint8_t>(p.params).subspan(2));
      if (s->silent) ++violations_.goal_not_applied;
      status(out, *s, e, {});
      return;
    }
    case Instruction::kSyncWrite: {
      if (p.params.size() < 4) return;
      const std::uint16_t address = get_u16(p.params, 0);
      const std::uint16_t length = get_u16(p.params, 2);
      if (length == 0) return;
      for (std::size_t at = 4; at + 1 + length <= p.params.size(); at += 1u + length) {
        if (Servo* s = find(p.params[at])) {
          (void)apply_write(*s, address, std::span<const std::uint8_t>(p.params).subspan(at + 1, length));
        }
      }
      return;
    }
    case Instruction::kSyncRead: {
      if (p.params.size() < 4) return;
      const std::uint16_t address = get_u16(p.params, 0);
      const std::uint16_t length = get_u16(p.params, 2);
      for (std::size_t at = 4; at < p.params.size(); ++at) {
        Servo* s = find(p.params[at]);
        if (!s) continue;
        if (address + length > sizeof s->table) continue;
        note_read(*s, address, length);
        status(out, *s, StatusError::kNone, std::span<const std::uint8_t>(s->table + address, length));
      }
      return;
    }
    default:
      if (Servo* s = find(p.id)) status(out, *s, StatusError::kInstructionError, {});
      return;
  }
}

Bytes SimulatedChain::receive(std::span<const std::uint8_t> bytes, std::int64_t now_ns) {
  advance(now_ns);
  receive_ns_ = now_ns;
  reader_.feed(bytes);
  Bytes out;
  for (;;) {
    ParseResult r = reader_.next();
    if (r.status == ParseStatus::kNeedMore) break;
    if (r.status != ParseStatus::kPacket) {
      ++bad_packets_;
      continue;  // a servo ignores what it cannot read
    }
    if (r.packet.instruction == static_cast<std::uint8_t>(Instruction::kStatus)) continue;
    ++packets_;
    handle(r.packet, out);
  }
  return out;
}

}  // namespace teleop::dynamixel
