#pragma once
// The arm server's control core: the fail-safe state machine, differential IK toward the
// commanded target, and a SIMULATED joint state integrated at a fixed step (q += qd dt: the
// joints do exactly what they are told, within their limits). Pure code: time is an argument.
//
// States (docs/arm.md):
//   kNoCommand --valid command--> kTracking (engaged) | kHolding (released)
//   kTracking <--engaged / released--> kHolding
//   any but kNoCommand --no valid command for command_timeout_s, or link_lost()--> kStale
//   kStale --next valid command--> kTracking | kHolding (no restart)
// In kTracking the joints follow ik_step(). Leaving kTracking starts a linear ramp of the
// joint velocities from their value at that moment to zero over stop_time_s, after which the
// joints hold; kNoCommand holds the start configuration. Every joint velocity, in every
// state, also passes limit_joint_velocity(), so no joint leaves its position limits.
// A command that is non-finite, has a non-unit quaternion or a position outside the
// workspace box is refused and counted: it neither becomes the target nor refreshes the
// timeout.

#include <Eigen/Geometry>
#include <cstdint>

#include "teleop/kinematics/arm_model.hpp"
#include "teleop/kinematics/ik.hpp"

namespace teleop::kinematics {

struct ControllerConfig {
  double command_timeout_s = 0.2;                                     // s
  double stop_time_s = 0.2;                                           // s, > 0
  Eigen::Vector3d workspace_min = Eigen::Vector3d(-1e9, -1e9, -1e9);  // m, base frame
  Eigen::Vector3d workspace_max = Eigen::Vector3d(1e9, 1e9, 1e9);
  IkConfig ik;
};

enum class ArmMode { kNoCommand, kTracking, kHolding, kStale };
const char* arm_mode_name(ArmMode m);

enum class CommandResult { kAccepted, kRefusedInvalid, kRefusedWorkspace };

struct ArmEvents {
  std::uint64_t refused_commands = 0;
  std::uint64_t joint_limit_events = 0;     // rising edges of "a joint was cut at its limit"
  std::uint64_t velocity_limit_events = 0;  // rising edges of "qd was scaled to qd_max"
  std::uint64_t singularity_events = 0;     // rising edges of "manipulability < threshold"
  std::uint64_t link_lost_events = 0;       // link_lost() calls
};

class ArmController {
 public:
  /// @pre home and posture have model.dof() values within the limits (else aborts,
  /// TELEOP_DEMAND: the loaders check what a user gives).
  ArmController(ArmModel model, Eigen::VectorXd home, Eigen::VectorXd posture,
                ControllerConfig config);

  /// A target (base frame) and the dead-man state, received at now_ns (any monotonic ns).
  [[nodiscard]] CommandResult command(const Eigen::Vector3d& position,
                                      const Eigen::Quaterniond& orientation, bool engaged,
                                      std::int64_t now_ns);
  /// The command stream's deadline was missed or its writer lost liveliness: stale until
  /// the next valid command.
  void link_lost();
  /// Advances the state machine and the joints by dt (s, > 0; else aborts), at now_ns.
  void step(double dt, std::int64_t now_ns);

  ArmMode mode() const { return mode_; }
  const ArmModel& model() const { return model_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  const Eigen::Isometry3d& flange() const { return flange_; }
  const Eigen::Isometry3d& target() const { return target_; }
  double manipulability() const { return manipulability_; }
  const ArmEvents& events() const { return events_; }

 private:
  ArmMode evaluate(std::int64_t now_ns) const;

  ArmModel model_;
  Eigen::VectorXd posture_;
  ControllerConfig config_;
  Eigen::VectorXd q_, qd_;
  Eigen::VectorXd ramp_from_;  // qd when the ramp to zero began
  double ramp_elapsed_s_ = 0.0;
  Eigen::Isometry3d flange_;
  Eigen::Isometry3d target_;
  bool engaged_ = false;
  bool have_command_ = false;
  bool link_lost_ = false;
  std::int64_t last_command_ns_ = 0;
  ArmMode mode_ = ArmMode::kNoCommand;
  double manipulability_ = 0.0;
  bool was_singular_ = false, was_velocity_limited_ = false, was_position_limited_ = false;
  ArmEvents events_;
};

}  // namespace teleop::kinematics
