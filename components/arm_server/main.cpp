// teleop-arm-server: teleop/arm/command -> a SIMULATED Cartesian arm -> teleop/arm/state.
//
// The model is a point-and-orientation end effector that moves toward the commanded target
// at bounded linear and angular speed, integrated at a fixed rate. Real arm kinematics (DH
// parameters, differential IK) are separate work. States:
// Every command becomes the target on arrival and is answered by a state at once; between
// commands the state goes out at idle_publish_hz. States:
//   NO_COMMAND --engaged command--> TRACKING <--engaged / released--> HOLDING
//   any --no command for command_timeout_ms--> STALE_COMMAND (stops, holds) --command--> ...

#include <Eigen/Geometry>
#include <atomic>
#include <mutex>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::arm_server {
namespace {

struct ArmServerConfig {
  double rate_hz = 1000.0;            // integration rate, Hz
  double idle_publish_hz = 100.0;     // state rate when no new command arrives, Hz
  double max_linear_speed = 0.5;      // m/s
  double max_angular_speed = 2.0;     // rad/s
  double command_timeout_ms = 200.0;  // no command for this long: STALE_COMMAND
  std::array<double, 3> initial_position_m{0.5, 0.0, 0.4};
};

ArmServerConfig load_config(const std::string& path) {
  ArmServerConfig c;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  root.get<double>("rate_hz", c.rate_hz, config::in_range(10.0, 10000.0));
  root.get<double>("idle_publish_hz", c.idle_publish_hz, config::in_range(1.0, 1000.0));
  root.get<double>("max_linear_speed", c.max_linear_speed, config::in_range(0.0, 5.0));
  root.get<double>("max_angular_speed", c.max_angular_speed, config::in_range(0.0, 20.0));
  root.get<double>("command_timeout_ms", c.command_timeout_ms, config::in_range(1.0, 60000.0));
  root.get_array<double, 3>("initial_position_m", c.initial_position_m);
  root.finish();
  return c;
}

class ArmServerComponent {
 public:
  ArmServerComponent(const ArmServerConfig& config, const dds::ParticipantOptions& options)
      : config_(config),
        name_(options.name),
        position_(config.initial_position_m[0], config.initial_position_m[1],
                  config.initial_position_m[2]),
        orientation_(Eigen::Quaterniond::Identity()),
        participant_(options),
        state_writer_(participant_, dds::kArmState),
        command_reader_(participant_, dds::kArmCommand,
                        [this](const ArmCommand& c, const dds::SampleMeta&) { on_command(c); }) {
    target_ = {position_, orientation_, false, 0, 0};
  }
  ArmServerComponent(const ArmServerComponent&) = delete;
  ArmServerComponent& operator=(const ArmServerComponent&) = delete;

  void run() {
    log::info("SIMULATED Cartesian arm at ", config_.rate_hz, " Hz; ", dds::kArmCommand.name,
              " -> ", dds::kArmState.name, " (QoS: ", participant_.qos_source(), ")");
    RateTimer timer(config_.rate_hz);
    const double dt = 1.0 / config_.rate_hz;
    const auto idle_period = static_cast<std::int64_t>(1e9 / config_.idle_publish_hz);
    while (!shutdown_requested()) {
      {
        const std::lock_guard lock(mutex_);
        const ArmStatus st = status();
        if (st == ARM_TRACKING) step_toward(dt);
        if (monotonic_ns() - last_publish_ns_ >= idle_period) publish(st);
      }
      timer.wait();
    }
    log::info("received ", commands_.load(), " commands (", rejected_.load(),
              " rejected); published ", seq_, " states");
    if (const auto d = command_reader_.delay_stats()) {
      log::info("injected delay on ", dds::kArmCommand.name, ": ", dds::describe(*d));
    }
  }

 private:
  struct Target {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
    bool engaged;
    std::uint64_t command_seq;
    std::int64_t origin_stamp_ns;
  };

  void on_command(const ArmCommand& c) {
    const auto& p = c.target().position();
    const auto& q = c.target().orientation();
    const Eigen::Vector3d pos(p.x(), p.y(), p.z());
    const Eigen::Quaterniond rot(q.w(), q.x(), q.y(), q.z());
    if (!pos.allFinite() || !rot.coeffs().allFinite() || std::abs(rot.norm() - 1.0) > 1e-3) {
      if (rejected_++ % 100 == 0) log::warn("refused arm command seq ", c.header().seq());
      return;
    }
    const std::lock_guard lock(mutex_);
    target_ = {pos, rot.normalized(), c.engaged(), c.header().seq(),
               c.header().origin_stamp_ns()};
    last_command_ns_ = monotonic_ns();
    ++commands_;
    // Every command is applied (becomes the target) on arrival: say so at once, so that
    // each command's latency is measured and none is hidden behind the next.
    publish(status());
  }

  /// Requires mutex_.
  ArmStatus status() const {
    if (last_command_ns_ == 0) return ARM_NO_COMMAND;
    if (monotonic_ns() - last_command_ns_ >
        static_cast<std::int64_t>(config_.command_timeout_ms * 1e6)) {
      return ARM_STALE_COMMAND;
    }
    return target_.engaged ? ARM_TRACKING : ARM_HOLDING;
  }

  /// Requires mutex_.
  void step_toward(double dt) {
    const Target& t = target_;
    const Eigen::Vector3d err = t.position - position_;
    const double max_step = config_.max_linear_speed * dt;
    position_ += err.norm() > max_step ? Eigen::Vector3d(err.normalized() * max_step) : err;
    const double angle = orientation_.angularDistance(t.orientation);
    const double max_turn = config_.max_angular_speed * dt;
    orientation_ = angle > max_turn ? orientation_.slerp(max_turn / angle, t.orientation)
                                    : t.orientation;
  }

  /// Requires mutex_.
  void publish(ArmStatus st) {
    const Target& t = target_;
    last_publish_ns_ = monotonic_ns();
    ArmState s;
    s.header().seq(seq_++);
    s.header().stamp_ns(realtime_ns());
    s.header().origin_stamp_ns(t.origin_stamp_ns);
    s.header().source(name_);
    s.status(st);
    s.applied_command_seq(t.command_seq);
    s.ee_pose().position().x(position_.x());
    s.ee_pose().position().y(position_.y());
    s.ee_pose().position().z(position_.z());
    s.ee_pose().orientation().w(orientation_.w());
    s.ee_pose().orientation().x(orientation_.x());
    s.ee_pose().orientation().y(orientation_.y());
    s.ee_pose().orientation().z(orientation_.z());
    if (!state_writer_.write(s)) log::warn("arm state write failed");
  }

  ArmServerConfig config_;
  std::string name_;
  std::mutex mutex_;                // guards everything of the model below
  Eigen::Vector3d position_;        // m
  Eigen::Quaterniond orientation_;
  Target target_;
  std::int64_t last_command_ns_ = 0;  // CLOCK_MONOTONIC; 0: none yet
  std::int64_t last_publish_ns_ = 0;  // CLOCK_MONOTONIC
  std::atomic<std::uint64_t> commands_{0}, rejected_{0};
  std::uint64_t seq_ = 0;            // under mutex_
  dds::Participant participant_;
  dds::Writer<ArmStatePubSubType> state_writer_;
  dds::Reader<ArmCommandPubSubType> command_reader_;  // last: calls into everything above
};

}  // namespace
}  // namespace teleop::arm_server

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::arm_server;
  CLI::App cli{"teleop-arm-server: teleop/arm/command -> SIMULATED arm -> teleop/arm/state"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  return app::run(cli, argc, argv, "arm-server", common, [&] {
    const ArmServerConfig config = load_config(common.config);
    ArmServerComponent server(config, {common.domain, common.qos,
                                       app::instance_name(common, "arm-server")});
    server.run();
    return app::kExitOk;
  });
}
