#pragma once
// A SIMULATED chain of X-series Dynamixel servos (docs/dynamixel.md): it answers Protocol 2.0
// instruction packets as servos do (ping, read, write, sync read, sync write over a control
// table per servo), moves each servo towards its goal with a first-order lag and a speed limit,
// injects faults (a silent id, corrupted CRCs, a hardware-error bit, a power cycle), and
// records what a driver must never do, so that tests catch it:
//   - a goal written, or torque enabled, before that servo's present position was read;
//   - a goal outside the servo's position limits (control table 48/52);
//   - a goal far from where the servo is (a jump), e.g. after a replug.
// Pure: bytes and an injected clock in, bytes out; the pty around it is PtyChain.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "teleop/dynamixel/protocol.hpp"

namespace teleop::dynamixel {

struct SimServoSpec {
  std::uint8_t id = 1;
  std::uint16_t model = 1240;          // XC330-M288
  std::int32_t position_ticks = 2048;  // at power-up
  std::int32_t min_position_ticks = xseries::kPositionMin;  // control table 52
  std::int32_t max_position_ticks = xseries::kPositionMax;  // control table 48
};

struct SimChainOptions {
  double time_constant_ms = 15.0;    // first-order lag of each servo towards its goal
  double max_speed_ticks_s = 6000.0;  // ~88 rev/min, an XC330-M288 unloaded at 5 V
};

/// What the chain saw a driver do (counted over the whole run, per servo and in total).
struct SimViolations {
  std::uint64_t goal_before_read = 0;    // goal written before the servo's position was read
  std::uint64_t torque_before_read = 0;  // torque enabled before the position was read
  std::uint64_t goal_outside_limits = 0;
  std::uint64_t goal_not_applied = 0;    // goals of a servo that was silent (not heard)
  std::int32_t max_goal_step_ticks = 0;  // the largest |goal - present| at a goal write
                                         // with torque on (since the last reset_max_step())
  bool operator==(const SimViolations&) const = default;
};

class SimulatedChain {
 public:
  SimulatedChain(std::vector<SimServoSpec> servos, SimChainOptions options = {});

  /// Feeds received bytes (any split) at `now_ns`; returns the bytes the chain sends back.
  Bytes receive(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  /// Moves every servo up to `now_ns`.
  void advance(std::int64_t now_ns);

  // Fault injection (each takes effect at the next packet).
  void set_silent(std::uint8_t id, bool silent);
  void set_corrupt_crc(std::uint8_t id, bool corrupt);
  /// The servo's status packets carry `as` for its id (a servo set to another's id); nullopt
  /// ends it. It still answers only what is addressed to `id`.
  void set_answer_as(std::uint8_t id, std::optional<std::uint8_t> as);
  /// The servo's status packets are cut after `keep` bytes (a torn packet: a glitch on the
  /// line, a servo reset mid-answer); 0 ends it.
  void set_torn(std::uint8_t id, std::size_t keep);
  /// The servo's status packets carry this error number (result fail, access error, ...)
  /// with their data; StatusError::kNone ends it.
  void set_status_error(std::uint8_t id, StatusError e);
  /// Before every status packet, `per_reply` well-formed status packets from `stray_id` (an
  /// id the chain does not hold: a babbling device on the line); 0 ends it.
  void set_babble(std::size_t per_reply, std::uint8_t stray_id = 200);
  /// Sets Hardware Error Status (70) bits: the servo turns its torque off and raises the alert
  /// bit in every status packet, as an X-series servo does, until power_cycle().
  void set_hardware_error(std::uint8_t id, std::uint8_t bits);
  /// Power off and on: torque off, hardware errors cleared, the goal register at the present
  /// position, and no position read since. `moved_ticks` moves every servo by that much while
  /// off (someone bent the fingers).
  void power_cycle(std::int32_t moved_ticks = 0);
  /// Forgets that positions were read (a new driver session: the replug of the USB cable).
  void new_session();

  // Observation.
  /// Called for every goal a servo takes (a write or a Sync Write of Goal Position within its
  /// limits): the servo's id, the goal in ticks and the time of the bytes that carried it
  /// (receive()'s now_ns). For a benchmark's timing of when a goal reached the servos.
  using GoalObserver = std::function<void(std::uint8_t id, std::int32_t goal_ticks, std::int64_t now_ns)>;
  void set_goal_observer(GoalObserver observer) { goal_observer_ = std::move(observer); }
  struct ServoState {
    std::uint8_t id = 0;
    double position_ticks = 0;
    std::int32_t goal_ticks = 0;
    bool torque = false;
    bool position_read = false;
    std::uint8_t hardware_error = 0;
    std::uint64_t goals_written = 0;
  };
  std::optional<ServoState> servo(std::uint8_t id) const;
  std::vector<std::uint8_t> ids() const;
  /// A control-table field of servo `id` (little-endian), or nullopt for an id not held.
  std::optional<std::uint32_t> register_value(std::uint8_t id, xseries::Field f) const;
  const SimViolations& violations() const { return violations_; }
  void reset_max_step() { violations_.max_goal_step_ticks = 0; }
  std::uint64_t packets_received() const { return packets_; }
  std::uint64_t bad_packets_received() const { return bad_packets_; }

 private:
  struct Servo {
    SimServoSpec spec;
    std::uint8_t table[256] = {};
    double position = 0;
    bool position_read = false;
    bool silent = false;
    bool corrupt_crc = false;
    std::optional<std::uint8_t> answer_as;
    std::size_t torn_keep = 0;
    StatusError forced_error = StatusError::kNone;
    std::uint64_t goals_written = 0;
  };
  Servo* find(std::uint8_t id);
  const Servo* find(std::uint8_t id) const;
  void sync_table(Servo& s);  // present values into the table
  std::uint8_t error_byte(const Servo& s, StatusError e) const;
  void status(Bytes& out, const Servo& s, StatusError e, std::span<const std::uint8_t> params) const;
  // Applies a write to one servo; the error the servo reports.
  StatusError apply_write(Servo& s, std::uint16_t address, std::span<const std::uint8_t> data);
  void note_read(Servo& s, std::uint16_t address, std::uint16_t length);
  void handle(const Packet& p, Bytes& out);

  std::vector<Servo> servos_;
  SimChainOptions options_;
  std::size_t babble_ = 0;
  std::uint8_t stray_id_ = 200;
  PacketReader reader_;
  std::int64_t last_ns_ = -1;
  SimViolations violations_;
  std::uint64_t packets_ = 0;
  std::uint64_t bad_packets_ = 0;
  GoalObserver goal_observer_;
  std::int64_t receive_ns_ = 0;  // the time of the bytes being handled
};

}  // namespace teleop::dynamixel
