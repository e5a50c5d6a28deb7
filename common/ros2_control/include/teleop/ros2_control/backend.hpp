#pragma once
// The ros2_control backends (docs/ros2_control.md): an arm or a hand of a lab's running
// ros2_control stack, commanded through a forward position controller or a joint trajectory
// controller and measured on /joint_states, in ROS 2's own wire form (rt/joint_states,
// sensor_msgs::msg::dds_::JointState_) over a Fast DDS participant of the backend's own on
// the lab's ROS_DOMAIN_ID (QoS: config/qos/ros2_control.xml).
//
//   ros2_control::Ros2ControlConfig cfg;
//   config::ConfigNode node = hardware_node.child("ros2_control");
//   ros2_control::read_ros2_control_config(node, cfg, profile_joint_names);
//   ros2_control::Ros2ControlHand hand(cfg, profile);
//   hand.activate(now_ns);   // waits for /joint_states and the controller; throws naming what lacks
//
// Publishing: write() keeps the latest setpoint; cycle() (hand) and read() (arm) publish it at
// command_rate_hz, so the server's loop must call them at least that often (they wait at most
// until the next command is due). Before the first valid /joint_states nothing is published
// and write() returns kNotReady; the first command, after start and after every fault, is the
// measured pose. Stale /joint_states, another writer on the command topic (when refused) or a
// controller that is gone give FAULT and hold: nothing is published until the fault ends.
// Times: now_ns as passed in; the time a call spends waiting for a sample is measured with the
// steady clock and added to it.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "teleop/hand/profile.hpp"
#include "teleop/hardware/hardware.hpp"
#include "teleop/ros2_control/config.hpp"

namespace teleop::ros2_control {

/// What a backend counted since construction.
struct Ros2ControlCounters {
  std::uint64_t states_received = 0;         // JointState samples taken from the topic
  std::uint64_t states_used = 0;             // of them, valid and matched
  std::uint64_t dropped_non_finite = 0;      // a configured joint's position or velocity NaN/inf
  std::uint64_t dropped_name_mismatch = 0;   // names not the configured set (after start)
  std::uint64_t dropped_size_mismatch = 0;   // position or velocity of another length than name
  std::uint64_t commands_published = 0;
  std::uint64_t writes_refused = 0;          // write() not kAccepted
  std::uint64_t other_publishers_seen = 0;   // other writers ever discovered on the command topic
  int other_publishers = 0;                  // other writers on the command topic now
  int subscribers = 0;                       // subscriptions our command writer matches now
};

class Link;  // the DDS side, shared by both backends (src/link.hpp)

/// A ros2_control arm. Joints: `joint_names`, the ROS 2 names in the arm model's order (the
/// arm server checks that there are as many as the model has joints).
class Ros2ControlArm final : public hardware::ArmHardware {
 public:
  /// Configuration only: nothing is opened. @throws ConfigError on an inconsistent config
  /// (no or duplicate names, controller_joints not a permutation of joint_names).
  Ros2ControlArm(Ros2ControlConfig config, std::vector<std::string> joint_names);
  ~Ros2ControlArm() override;

  std::string describe() const override;
  /// Creates the participant, waits (start_timeout_s) for a valid /joint_states and for the
  /// controller's subscription. @throws ResourceError naming the missing and the extra joint
  /// names, a topic without a publisher, a controller without a subscription.
  void activate(std::int64_t now_ns) override;
  void deactivate() noexcept override;
  [[nodiscard]] std::optional<hardware::ArmMeasurement> read(
      std::int64_t now_ns, std::chrono::microseconds timeout) override;
  [[nodiscard]] hardware::WriteStatus write(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                            std::int64_t now_ns) override;
  [[nodiscard]] hardware::HealthReport health(std::int64_t now_ns) const override;

  Ros2ControlCounters counters() const;
  const Ros2ControlConfig& config() const;

 private:
  std::unique_ptr<Link> link_;
};

/// A ros2_control hand: the hand profile's joints, under the names cfg.joints (the profile's
/// joint names when that is empty), in the profile's order; values in the profile's units,
/// which must be the controller's (rad for revolute joints).
class Ros2ControlHand final : public hardware::HandHardware {
 public:
  /// @throws ConfigError as Ros2ControlArm's, and when cfg.joints has not the profile's count.
  Ros2ControlHand(Ros2ControlConfig config, const hand::HandProfile& profile);
  ~Ros2ControlHand() override;

  std::string describe() const override;
  void activate(std::int64_t now_ns) override;
  void deactivate() noexcept override;
  /// Waits at most `timeout` (and no longer than until the next command is due) for a
  /// /joint_states sample, hands the latest to `sink` (applied: the setpoint last published,
  /// i.e. sent to the controller, not confirmed by it), and publishes the command when due.
  void cycle(std::int64_t now_ns, std::chrono::microseconds timeout,
             hardware::HandMeasurementSink& sink) override;
  [[nodiscard]] hardware::WriteStatus write(std::span<const double> setpoint,
                                            const hardware::SetpointTag& tag,
                                            std::int64_t now_ns) override;
  [[nodiscard]] hardware::HealthReport health(std::int64_t now_ns) const override;
  /// The counters, for the hand server's exit line (summary_of()).
  std::string summary() const override;

  Ros2ControlCounters counters() const;
  const Ros2ControlConfig& config() const;

 private:
  std::unique_ptr<Link> link_;
};

/// One line of the counters: "ros2_control: 812 joint states received, 540 used (270 with a
/// NaN or infinite value dropped, 0 with other names, 0 of other lengths); 3101 commands
/// published, 0 refused; 1 other publisher seen on the command topic".
std::string summary_of(const Ros2ControlCounters& c);

}  // namespace teleop::ros2_control
