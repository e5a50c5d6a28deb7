#pragma once
// The hardware interface of the hand and the arm (docs/hardware.md), in the spirit of
// ros2_control's split between hardware components and controllers: a backend reads the
// measured state, takes a setpoint, and reports faults; it decides nothing. The controller
// (the hand server's and the arm server's cores) validates, saturates, limits speed and rate,
// handles stale commands and chooses what to send; the backend only moves what it is given.
//
// Lifecycle: construct (configuration only: nothing is opened), activate() (open the device,
// check it, learn the measured pose; no goal is written), then cycle() in the server's loop and
// write() from the command path, then deactivate() (torque off or the backend's safe stop,
// as configured). Threads: write() and health() may run on another thread than cycle() (the
// DDS listener's): a backend guards its own state. cycle() is called by one thread.
// Time is any monotonic clock in ns, passed in: backends read no clock of their own for their
// decisions, so tests inject one.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "teleop/hand/profile.hpp"

namespace teleop::hardware {

/// Which command a setpoint carries, so that a measured state can name the command the
/// hardware applied (teleop/hand/state's applied_command_seq and origin_stamp_ns).
struct SetpointTag {
  std::uint64_t command_seq = 0;     // Header.seq of the command (0: the controller's own, e.g. safe pose)
  std::int64_t origin_stamp_ns = 0;  // Header.origin_stamp_ns of the command (0: none)
  /// The controller's number of this setpoint: 1 for its first, then +1 a setpoint. A
  /// backend hands it back unchanged in HandMeasurement::applied.
  std::uint64_t index = 0;
  bool operator==(const SetpointTag&) const = default;
};

/// What the hardware is doing, as the controller folds it into the published status.
enum class Health {
  kStarting,  // activated, the measured pose not known yet: no setpoint may be written
  kOk,        // measuring and taking setpoints
  kFault,     // a fault (no reply, CRC errors, a servo's error bit, a stale state, another
              // host): the controller writes nothing and reports FAULT
  kBusOff,    // the bus is off (CAN): nothing can be sent until it recovers
};
const char* health_name(Health h);

struct HealthReport {
  Health health = Health::kStarting;
  /// One line for the log, naming what is wrong ("servo 7: no status packet in 3 cycles",
  /// "/joint_states stale: no valid state for more than 100 ms"); empty when kOk. The controller logs it once when it
  /// starts and once when it ends.
  std::string reason;
  bool operator==(const HealthReport&) const = default;
};

/// The outcome of a write().
enum class WriteStatus {
  kAccepted,    // sent, or held as the next cycle's goal (the latest write wins)
  kNotReady,    // Health::kStarting: nothing written
  kFault,       // Health::kFault: nothing written
  kBusOff,      // Health::kBusOff: nothing written
  kOtherHost,   // another commanding host on the same bus or topic: nothing written
};

/// What the controller is doing, for hardware whose protocol carries it (the CAN hand's
/// host heartbeat says whether the host is commanding, holding or ramping to the safe pose).
enum class ControllerState { kIdle, kCommanding, kHolding, kSafePose };

/// A measured hand state.
struct HandMeasurement {
  hand::JointVector joints;  // the profile's units and joint order
  /// The setpoint the hardware confirms applying (the CAN hand's answer to a setpoint; a
  /// servo chain's goal acknowledged in the cycle this measurement closes). nullopt: this
  /// measurement confirms none.
  std::optional<SetpointTag> applied;
};

/// Where a hand backend's cycle() hands what it measured. Called on cycle()'s thread, from
/// inside cycle(); must not call back into the backend's cycle().
class HandMeasurementSink {
 public:
  virtual ~HandMeasurementSink() = default;
  virtual void on_measurement(const HandMeasurement& m, std::int64_t now_ns) = 0;
};

/// A robot hand: CAN (the project's protocol), Dynamixel servos, a ros2_control hand, or a
/// SIMULATED one. Joints are the hand profile's, in its units and order.
class HandHardware {
 public:
  virtual ~HandHardware() = default;
  HandHardware() = default;
  HandHardware(const HandHardware&) = delete;
  HandHardware& operator=(const HandHardware&) = delete;

  /// One line for the start-up log: "Dynamixel chain on /dev/ttyUSB0 at 4000000 baud, 16
  /// servos (ids 0..15)".
  virtual std::string describe() const = 0;
  /// Opens and checks the hardware; writes no goal. @throws teleop::ResourceError naming what
  /// is wrong (a missing servo id, a model of another kind, a device that does not open).
  virtual void activate(std::int64_t now_ns) = 0;
  /// Stops commanding (torque off where configured), closes. Safe to call twice. No throw.
  virtual void deactivate() noexcept = 0;
  /// One pass of the backend's I/O: waits at most `timeout` for input, hands every
  /// measurement that arrived to `sink`, and does the backend's periodic work when due (a
  /// heartbeat; a servo chain's write-then-read cycle). Never throws: failures become health.
  virtual void cycle(std::int64_t now_ns, std::chrono::microseconds timeout,
                     HandMeasurementSink& sink) = 0;
  /// A setpoint the controller already validated, saturated and limited. Sent at once or at
  /// the next cycle (the latest write wins); never blocks on the device for long.
  [[nodiscard]] virtual WriteStatus write(std::span<const double> setpoint, const SetpointTag& tag,
                                          std::int64_t now_ns) = 0;
  [[nodiscard]] virtual HealthReport health(std::int64_t now_ns) const = 0;
  /// What the controller is doing now (called at every tick, and when it changes). Most
  /// hardware ignores it.
  virtual void controller_state(ControllerState /*state*/, std::int64_t /*now_ns*/) {}
  /// The backend's own counts for the server's exit line ("3 bad state frames, 0 error
  /// frames"), or empty.
  virtual std::string summary() const { return {}; }
};

/// A measured arm state.
struct ArmMeasurement {
  Eigen::VectorXd q;   // rad, the arm model's joint order
  Eigen::VectorXd qd;  // rad/s (zero where the hardware reports no velocity)
};

/// A robot arm: SIMULATED joints, or a ros2_control arm. Joints are the arm model's.
class ArmHardware {
 public:
  virtual ~ArmHardware() = default;
  ArmHardware() = default;
  ArmHardware(const ArmHardware&) = delete;
  ArmHardware& operator=(const ArmHardware&) = delete;

  virtual std::string describe() const = 0;
  /// As HandHardware::activate(). @throws teleop::ResourceError.
  virtual void activate(std::int64_t now_ns) = 0;
  virtual void deactivate() noexcept = 0;
  /// The latest measured state, waiting at most `timeout` for a new one; nullopt while none
  /// has ever arrived. Never throws.
  [[nodiscard]] virtual std::optional<ArmMeasurement> read(std::int64_t now_ns,
                                                           std::chrono::microseconds timeout) = 0;
  /// Joint position setpoints (rad) and the velocities the controller planned to reach them
  /// (rad/s), already within the model's limits.
  [[nodiscard]] virtual WriteStatus write(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                          std::int64_t now_ns) = 0;
  [[nodiscard]] virtual HealthReport health(std::int64_t now_ns) const = 0;
};

inline const char* health_name(Health h) {
  switch (h) {
    case Health::kStarting:
      return "STARTING";
    case Health::kOk:
      return "OK";
    case Health::kFault:
      return "FAULT";
    case Health::kBusOff:
      return "BUS_OFF";
  }
  return "UNKNOWN";
}

}  // namespace teleop::hardware
