#pragma once
// The SIMULATED hand at the far end of the CAN bus (docs/can-protocol.md), of a hand profile
// (docs/hands.md): an SAH's 13 joints (the distal joints follow the medium ones in the
// hardware, so they are not modelled), or an ADAPT's 12 servo motors. It applies complete
// setpoint vectors whose sequence number is newer than the last (any number, for the first
// vector of a new host session: a host heartbeat with another session) and whose values lie in
// the joint ranges, moves each joint toward its setpoint through the profile's first-order lag
// and speed limit (teleop::hand::SimulatedJoints), answers each applied command with its
// measured joints (at most one state per min_state_period_ms), sends its state every
// state_period_ms when idle, and a heartbeat announcing its profile. Without host heartbeats
// for host_timeout_ms it holds where it is.
//
// Time is an argument (any monotonic clock, ns): the hand reads no clock of its own, so tests
// drive it with an injected one. Not thread-safe: one thread calls on_frame() and tick().
//
//   SimulatedCanHand hand(config, faults, bus);
//   hand.start(now);
//   loop: if (auto f = bus.receive(1)) hand.on_frame(*f, now); hand.tick(now);

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "teleop/can/bus_config.hpp"
#include "teleop/can/codec.hpp"
#include "teleop/can/frame.hpp"
#include "teleop/hand/profile.hpp"
#include "teleop/hand/simulated_joints.hpp"

namespace teleop::hand_sim {

/// teleop-hand-sim's configuration (--config FILE, config/components/hand_sim.yaml).
struct HandSimConfig {
  hand::HandProfile profile = hand::sah_profile();  // joints, ranges, speeds, lag, CAN scale
  double range_tolerance = 0.01;    // profile units: setpoints this far beyond a range are clamped
  std::optional<double> max_speed;  // units/s, every joint; default: the profile's
  std::optional<double> time_constant_ms;  // the joints' lag, ms; default: the profile's
  double state_period_ms = 10.0;           // state frames when no command arrives, ms
  double min_state_period_ms = 0.0;        // at most one state per this, ms; 0: one per command
                                           // (2 keeps a 1 Mbit/s bus below 80 % at 1 kHz)
  double heartbeat_period_ms = 100.0;      // hand heartbeat period, ms
  double host_timeout_ms = 500.0;          // no host heartbeat for this long: hold
  can::BusConfig can;
};

/// Reads teleop-hand-sim's config file for `profile`; an empty path gives the defaults.
/// Refuses the rad keys for a profile in motor units, unknown keys and bad values.
/// @throws teleop::ConfigError naming file, key, value and what was expected.
HandSimConfig load_hand_sim_config(const std::string& path, const hand::HandProfile& profile);

/// Fault injection, for the tests of the host's fail-safe behaviour (teleop-hand-sim's flags).
struct HandSimFaults {
  std::optional<double> stop_heartbeat_after_s;  // no heartbeat from S s after start()
  int drop_frames = 0;                           // ignore this many setpoint frames ...
  int drop_after_commands = 0;                   // ... once this many commands were applied
  std::optional<double> bus_off_at_s;    // a simulated bus-off error frame at S s (udp bus only)
  double bus_off_for_s = 0.5;            // ... and "controller restarted" this much later
  std::optional<double> freeze_after_s;  // from S s on the joints stop following (kFrozen)
  bool announce_profile = true;  // false: the 3-byte heartbeat of a hand that predates profiles
};

/// What the hand counted since start().
struct HandSimCounters {
  std::uint64_t applied = 0;        // setpoint vectors applied
  std::uint64_t refused_range = 0;  // beyond a joint's range (more than range_tolerance)
  std::uint64_t refused_stale = 0;  // a sequence number not newer than the last applied
  std::uint64_t bad_segments = 0;   // segments of a bad length or out of order
  std::uint64_t dropped = 0;        // setpoint frames dropped by fault injection
  std::uint64_t states_sent = 0;    // state vectors sent
};

class SimulatedCanHand {
 public:
  /// Called for each setpoint vector applied: its sequence number, the values (the profile's
  /// units, before clamping into the ranges) and the time it was applied.
  using AppliedObserver =
      std::function<void(std::uint8_t seq, std::span<const double> setpoint, std::int64_t now_ns)>;

  /// `bus` is borrowed (the hand's end of it) and must outlive the hand.
  SimulatedCanHand(HandSimConfig config, HandSimFaults faults, can::Bus& bus);
  SimulatedCanHand(const SimulatedCanHand&) = delete;
  SimulatedCanHand& operator=(const SimulatedCanHand&) = delete;

  /// The clock's start: fault times count from here; the first state and heartbeat go out at
  /// the first tick().
  void start(std::int64_t now_ns);
  /// One frame from the bus, received at `now_ns`.
  void on_frame(const can::Frame& frame, std::int64_t now_ns);
  /// The periodic work due at `now_ns`: a pending state, the idle state, the heartbeat, the
  /// host timeout, injected bus faults. Call it at least every millisecond.
  void tick(std::int64_t now_ns);

  void set_applied_observer(AppliedObserver observer) { observer_ = std::move(observer); }
  const HandSimCounters& counters() const { return counters_; }
  /// The measured joints, in the profile's units.
  std::span<const double> position() const { return joints_.position().span(); }
  can::HandError error() const { return error_; }
  bool host_lost() const { return host_lost_; }
  const HandSimConfig& config() const { return config_; }
  double time_constant_s() const { return joints_.time_constant_s(); }

 private:
  static std::int64_t period(double ms) { return static_cast<std::int64_t>(ms * 1e6); }
  double elapsed_s(std::int64_t now) const { return static_cast<double>(now - start_ns_) * 1e-9; }
  void integrate(std::int64_t now);
  void send_state(std::uint8_t seq, std::int64_t now);
  void inject_bus_faults(std::int64_t now);
  void send_error(std::uint32_t error_class);

  HandSimConfig config_;
  HandSimFaults faults_;
  can::Bus& bus_;
  can::SegmentAssembler assembler_;
  hand::SimulatedJoints joints_;  // measured and setpoint, in the profile's units
  std::vector<can::Frame> frames_;
  AppliedObserver observer_;
  HandSimCounters counters_;
  std::int64_t start_ns_ = 0, last_update_ns_ = 0, last_state_ns_ = 0;
  std::int64_t last_host_heartbeat_ns_ = 0, next_state_ns_ = 0, next_heartbeat_ns_ = 0;
  std::uint8_t last_seq_ = 255;  // the host numbers from 0: nothing applied yet
  bool have_applied_ = false;    // false: the next complete vector is applied whatever its number
  std::uint32_t host_session_ = can::kNoSession;
  bool host_lost_ = false;
  bool state_pending_ = false;  // a command was applied and its state is not sent yet
  bool bus_off_sent_ = false, restart_sent_ = false;
  can::HandError error_ = can::HandError::kNone;
  std::uint8_t heartbeat_counter_ = 0;
};

}  // namespace teleop::hand_sim
