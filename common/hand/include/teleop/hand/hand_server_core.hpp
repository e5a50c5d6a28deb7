#pragma once
// The hand server's control core: the fail-safe state machine between teleop/hand/command
// and the hand's CAN bus (docs/can-protocol.md), for the hand of its profile (docs/hands.md:
// the SAH's 13 joints in rad, the ADAPT's 12 motors 0..1, ...). Pure code: time is an
// argument (any monotonic ns), CAN frames go to a sink, states come out as plain structs.
// Nothing on the command and frame paths allocates. Not thread-safe: the caller serialises
// every call (the component holds one mutex).
//
// Status of every published state (the state table of docs/can-protocol.md), first match:
//   kBusOff       a bus-off error frame, until a controller restart frame or, with
//                 BusOffRecovery::kAuto, bus_off_retry_ms later; nothing is sent meanwhile
//   kFault        no hand heartbeat for hand_heartbeat_timeout_ms; the hand reports a fault, or
//                 that it lost the host heartbeat (it holds) or its joints are frozen; the
//                 hand's heartbeat announces another profile than this core's (or none, which
//                 is an SAH, to a core of another profile): no setpoint is sent; or a
//                 heartbeat of another host session was on the bus within
//                 hand_heartbeat_timeout_ms (two hosts on one bus: this core sends no
//                 setpoint meanwhile, since the hand cannot tell their setpoints apart)
//   kNoCommand    no valid command yet
//   kSafePose     no valid command for command_timeout_ms + safe_pose_after_ms: the setpoint
//                 ramps from the hand's measured joints to the profile's safe pose at its
//                 safe_pose_speed, then the safe pose is sent again every
//                 heartbeat_period_ms (a hand that rebooted meanwhile gets it too)
//   kStaleCommand no valid command for command_timeout_ms: nothing new is sent, the hand holds
//   kUnconfirmed  setpoints are sent, but the hand has not yet confirmed applying one of this
//                 core's setpoints since commands (re)started (the first command, or the
//                 first after a stale, safe-pose or no-command spell), or the oldest setpoint
//                 sent after the last confirmed one is older than apply_timeout_ms
//   kOk           otherwise
// The hand confirms a setpoint by answering with state frames that carry its 8-bit sequence
// number. A state frame whose number this core has not sent, or had not sent when the hand was
// already reporting that same number (the hand's left-over from an earlier host), or sent
// before this core had heard any state vector (so it did not know which number the hand was
// reporting), confirms nothing: only the hand's answers to this core's setpoints map back to
// a command.
// A new core is a new host session: its heartbeats carry `session`, and it sends one before
// its first setpoint, so that a hand of protocol version 2 resets its sequence expectation.
// No setpoint goes out before a hand heartbeat said that the hand is of this core's profile
// (same id and joint count; a heartbeat without a profile is taken as an SAH's).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "teleop/can/codec.hpp"
#include "teleop/can/frame.hpp"
#include "teleop/hand/profile.hpp"

namespace teleop::hand {

/// The statuses of teleop/hand/state, in the order of the IDL's HandStatus.
enum class HandServerStatus {
  kNoCommand,
  kOk,
  kStaleCommand,
  kSafePose,
  kFault,
  kBusOff,
  kUnconfirmed,
};
const char* hand_server_status_name(HandServerStatus s);

enum class BusOffRecovery {
  kAuto,    // resume bus_off_retry_ms after a bus-off, or at a controller restart
  kManual,  // resume only at a controller restart
};

struct HandServerCoreConfig {
  /// The hand: joint count, saturation limits, safe pose and its ramp speed, CAN scale and
  /// command modes, in the profile's units (the SAH's by default). Valid (check_hand_profile).
  HandProfile profile = sah_profile();
  double command_timeout_ms = 200.0;         // no command for this long: kStaleCommand
  double safe_pose_after_ms = 1000.0;        // stale for this long more: kSafePose
  double hand_heartbeat_timeout_ms = 500.0;  // no hand heartbeat for this long: kFault
  double heartbeat_period_ms = 100.0;        // host heartbeat period, > 0
  double state_period_ms = 50.0;             // publish at least this often, > 0
  double apply_timeout_ms = 100.0;           // a sent setpoint unconfirmed this long: kUnconfirmed
  BusOffRecovery bus_off_recovery = BusOffRecovery::kAuto;
  double bus_off_retry_ms = 1000.0;
};

/// What the core hands to the component to publish as teleop::HandState.
struct HandStateReport {
  HandServerStatus status = HandServerStatus::kNoCommand;
  /// The DDS seq of the command the hand last confirmed applying (0: none yet). The hand's
  /// answers to the safe-pose ramp carry that same command (the last one it applied).
  std::uint64_t applied_command_seq = 0;
  /// That command's origin_stamp_ns when this report answers the hand's state frames for an
  /// operator command; 0 otherwise (periodic reports, the hand's answers to the ramp).
  std::int64_t origin_stamp_ns = 0;
  /// The hand's last measured joints in the profile's units (rad for the SAH, motor
  /// commands for the ADAPT); each joint's lower limit until the hand reports.
  JointVector joints;
  /// True when the hand's state frames caused this report (false: the periodic one).
  bool from_hand = false;
  /// The state frames' 8-bit sequence number, when from_hand.
  std::uint8_t can_seq = 0;
};

/// Where the core's output goes. Called from inside the core's methods, under the caller's
/// serialisation; must not call back into the core.
class HandServerSink {
 public:
  virtual ~HandServerSink() = default;
  /// A frame for the bus, in the order given. A frame the transport drops is the transport's
  /// to count; the core does not retry.
  virtual void send(const can::Frame& frame) = 0;
  virtual void publish(const HandStateReport& state) = 0;
};

/// A command from teleop/hand/command: the fields the core needs.
struct HandCommandInput {
  std::uint64_t seq = 0;             // Header.seq
  std::int64_t origin_stamp_ns = 0;  // Header.origin_stamp_ns
  CommandMode mode = CommandMode::kJoint;  // the mapping that made it
  std::span<const double> joints;          // in the profile's units and joint order
};

enum class CommandResult {
  kSent,            // saturated if needed, encoded and handed to the sink
  kRefused,         // not the profile's joint count of finite values: nothing sent, the hand holds
  kRefusedMode,     // a mode the profile does not take (a gesture command for an SAH): ditto
  kHeldBackBusOff,  // valid, but the bus is off: nothing sent
  kHeldBackOtherHost,  // valid, but another host is on the bus: nothing sent
  kHeldBackHand,       // valid, but no hand of this profile announced itself (yet): nothing sent
};

struct HandServerCounters {
  std::uint64_t commands_sent = 0;
  std::uint64_t refused = 0;    // commands refused: kRefused and kRefusedMode
  std::uint64_t saturated = 0;  // setpoint values cut at a joint limit
  std::uint64_t held_back = 0;  // setpoints not sent because the bus was off
  std::uint64_t held_back_other_host = 0;  // setpoints not sent: another host on the bus
  std::uint64_t held_back_hand = 0;        // setpoints not sent: no hand of this profile heard
  std::uint64_t other_host_heartbeats = 0;  // heartbeats of another host session seen
  std::uint64_t states_published = 0;
  std::uint64_t bad_frames = 0;     // state segments of a wrong length or out of order
  std::uint64_t error_passive = 0;  // error-passive reports of the controller
};

class HandServerCore {
 public:
  /// `session`: this host session's number, nonzero, different from the previous session's
  /// (a random one). `now_ns`: the start; the hand gets one heartbeat timeout to show up.
  /// @pre session != 0, the config's periods > 0, a valid profile (check_hand_profile)
  /// (aborts otherwise: the loaders validate user input).
  HandServerCore(const HandServerCoreConfig& config, std::uint32_t session, std::int64_t now_ns,
                 HandServerSink& sink);
  HandServerCore(const HandServerCore&) = delete;
  HandServerCore& operator=(const HandServerCore&) = delete;

  /// A command received at now_ns.
  [[nodiscard]] CommandResult command(const HandCommandInput& cmd, std::int64_t now_ns);
  /// A frame received from the bus at now_ns (data or error frame).
  void on_frame(const can::Frame& frame, std::int64_t now_ns);
  /// Periodic work, every 10 ms or so: heartbeats every heartbeat_period_ms, the safe-pose
  /// ramp (a step of the profile's safe_pose_speed times the time since the last tick, at most
  /// 0.1 s of it), the bus-off retry, a state at least every state_period_ms.
  void tick(std::int64_t now_ns);

  [[nodiscard]] HandServerStatus status(std::int64_t now_ns) const;
  bool bus_off() const { return bus_off_; }
  /// The session of the last heartbeat of another host seen on the bus (nullopt: none yet;
  /// can::kNoSession: a version-1 host), and whether it was within hand_heartbeat_timeout_ms.
  std::optional<std::uint32_t> other_host_session() const { return other_host_session_; }
  bool other_host_present(std::int64_t now_ns) const;
  /// What the hand's last heartbeat announced (nullopt: no hand heartbeat yet). A heartbeat
  /// without a profile reads as can::kNoProfile and 0 joints.
  struct HandAnnouncement {
    std::uint8_t profile_id = can::kNoProfile;
    std::uint8_t joint_count = 0;
  };
  std::optional<HandAnnouncement> hand_announcement() const { return hand_announcement_; }
  /// True while the hand's last heartbeat announced this core's profile (an SAH core also
  /// takes a heartbeat without a profile). False before any hand heartbeat.
  bool hand_matches_profile() const { return hand_matches_; }
  std::uint32_t session() const { return session_; }
  const HandServerCounters& counters() const { return counters_; }
  const HandServerCoreConfig& config() const { return config_; }

 private:
  struct InFlight {
    std::uint64_t command_seq = 0;
    std::int64_t origin_stamp_ns = 0;  // 0 for the core's own safe-pose setpoints
    std::int64_t sent_ns = 0;
    std::uint64_t sent_index = 0;  // 1 for this core's first setpoint, then +1 each
    bool valid = false;            // sent by this core
    bool ambiguous = false;        // the hand was reporting this number when it was sent
  };
  static std::int64_t ns(double ms) { return static_cast<std::int64_t>(ms * 1e6); }
  bool send_setpoint(const JointVector& setpoint, const InFlight& what, std::int64_t now_ns);
  void send_heartbeat(std::int64_t now_ns);
  void safe_pose_step(double dt_s, std::int64_t now_ns);
  void on_state_vector(std::uint8_t can_seq, std::int64_t now_ns);
  void publish(const InFlight& applied, bool from_hand, std::uint8_t can_seq, std::int64_t now_ns);

  HandServerCoreConfig config_;
  std::uint32_t session_;
  HandServerSink& sink_;
  can::SegmentAssembler state_assembler_;
  std::vector<can::Frame> frames_;
  std::array<InFlight, 256> in_flight_{};  // by 8-bit CAN sequence number
  unsigned next_seq8_ = 0;
  JointVector measured_;
  bool have_command_ = false;
  std::int64_t last_command_ns_ = 0;
  std::uint64_t last_command_seq_ = 0;
  std::int64_t last_hand_heartbeat_ns_;
  can::HandCondition hand_condition_ = can::HandCondition::kOk;
  can::HandError hand_error_ = can::HandError::kNone;
  bool hand_lost_host_before_us_ = false;  // its error 3 predates this core's heartbeats
  std::int64_t first_heartbeat_ns_ = 0;
  std::optional<std::uint8_t> last_reported_seq8_;  // of the hand's latest state vector
  bool have_measured_ = false;  // a state vector arrived: measured_ is the hand's
  std::optional<HandAnnouncement> hand_announcement_;
  bool hand_matches_ = false;
  std::optional<std::uint32_t> other_host_session_;
  std::int64_t other_host_ns_ = 0;  // when its last heartbeat was seen
  // The safe-pose ramp: where its setpoint is (from the measured joints at entry).
  bool ramping_ = false;
  JointVector ramp_;
  JointVector safe_pose_;  // the profile's, in a vector: the ramp's target
  std::int64_t next_safe_resend_ns_ = 0;
  // Confirmation: the newest confirmed setpoint, and when the oldest one sent after it was.
  std::uint64_t setpoints_sent_ = 0;
  std::uint64_t confirmed_index_ = 0;  // sent_index of the newest confirmed setpoint; 0: none
  std::uint64_t confirmed_command_seq_ = 0;
  // sent_index of the last setpoint before commands (re)started: OK needs a newer confirmed.
  std::uint64_t resume_index_ = 0;
  std::optional<std::int64_t> unconfirmed_since_ns_;  // nullopt: all sent ones confirmed
  bool bus_off_ = false;
  std::int64_t bus_off_since_ns_ = 0;
  bool heartbeat_sent_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  std::uint8_t heartbeat_counter_ = 0;
  std::int64_t last_tick_ns_ = 0;
  std::int64_t last_state_published_ns_ = 0;
  HandServerCounters counters_;
};

}  // namespace teleop::hand
