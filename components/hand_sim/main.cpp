// teleop-hand-sim: the SIMULATED hand at the far end of the CAN bus. It applies setpoint
// frames within joint ranges and a joint speed limit, answers each applied command with
// state frames, sends state at a fixed rate when idle, and a heartbeat. No DDS: it talks CAN
// only, as the real hand does.

#include <algorithm>
#include <array>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/can/bus_config.hpp"
#include "teleop/can/codec.hpp"
#include "teleop/config/bus_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/mapping/joint_space.hpp"

namespace teleop::hand_sim {
namespace {

struct HandSimConfig {
  std::array<mapping::Range, mapping::kSahJointCount> joint_ranges =
      mapping::JointSpaceConfig::default_sah_joint_ranges();  // rad
  double max_speed_rad_s = 6.0;       // joint speed limit, rad/s
  double state_period_ms = 10.0;      // state frames when no command arrives, ms
  double heartbeat_period_ms = 100.0; // hand heartbeat period, ms
  can::BusConfig can;
};

HandSimConfig load_config(const std::string& path) {
  HandSimConfig c;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  root.get<double>("max_speed_rad_s", c.max_speed_rad_s, config::in_range(0.01, 100.0));
  root.get<double>("state_period_ms", c.state_period_ms, config::in_range(1.0, 10000.0));
  root.get<double>("heartbeat_period_ms", c.heartbeat_period_ms, config::in_range(1.0, 10000.0));
  config::read_bus_config(root.child("can"), c.can);
  root.finish();
  return c;
}

class HandSimComponent {
 public:
  HandSimComponent(const HandSimConfig& config, int domain)
      : config_(config),
        bus_(can::open_bus(config.can, can::BusEnd::kHand, domain)),
        assembler_(can::kCommandBaseId, mapping::kSahJointCount) {
    for (std::size_t j = 0; j < joints_.size(); ++j) joints_[j] = config.joint_ranges[j].min;
    setpoint_ = joints_;
  }
  HandSimComponent(const HandSimComponent&) = delete;
  HandSimComponent& operator=(const HandSimComponent&) = delete;

  void run() {
    log::info("SIMULATED hand on ", bus_->describe());
    last_update_ns_ = monotonic_ns();
    std::int64_t next_state = last_update_ns_;
    std::int64_t next_heartbeat = last_update_ns_;
    while (!shutdown_requested()) {
      if (const auto frame = bus_->receive(2)) {
        if (assembler_.feed(*frame) == can::FeedStatus::kComplete) {
          apply(assembler_.vector());
          send_state(assembler_.seq());
          next_state = monotonic_ns() + period(config_.state_period_ms);
        }
      }
      const std::int64_t now = monotonic_ns();
      if (now >= next_state) {
        integrate();
        send_state(last_seq_);
        next_state = now + period(config_.state_period_ms);
      }
      if (now >= next_heartbeat) {
        can::Frame hb;
        hb.id = can::kHandHeartbeatId;
        hb.dlc = 1;
        hb.data[0] = 0;  // status: ok
        (void)bus_->send(hb);
        next_heartbeat = now + period(config_.heartbeat_period_ms);
      }
    }
    log::info("applied ", applied_, " commands");
  }

 private:
  static std::int64_t period(double ms) { return static_cast<std::int64_t>(ms * 1e6); }

  void apply(const std::vector<double>& setpoint) {
    integrate();
    for (std::size_t j = 0; j < setpoint_.size(); ++j) {
      setpoint_[j] = std::clamp(setpoint[j], config_.joint_ranges[j].min,
                                config_.joint_ranges[j].max);
    }
    last_seq_ = assembler_.seq();
    ++applied_;
  }

  /// Moves every joint toward its setpoint at most max_speed since the last update.
  void integrate() {
    const std::int64_t now = monotonic_ns();
    const double step = config_.max_speed_rad_s * static_cast<double>(now - last_update_ns_) * 1e-9;
    last_update_ns_ = now;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      joints_[j] += std::clamp(setpoint_[j] - joints_[j], -step, step);
    }
  }

  void send_state(std::uint8_t seq) {
    if (can::encode_joints(can::kStateBaseId, seq, joints_, frames_) != can::EncodeStatus::kOk) {
      return;
    }
    for (const can::Frame& f : frames_) (void)bus_->send(f);
  }

  HandSimConfig config_;
  std::unique_ptr<can::Bus> bus_;
  can::SegmentAssembler assembler_;
  std::array<double, mapping::kSahJointCount> joints_{};    // measured, rad
  std::array<double, mapping::kSahJointCount> setpoint_{};  // rad
  std::vector<can::Frame> frames_;
  std::int64_t last_update_ns_ = 0;
  std::uint8_t last_seq_ = 255;  // the host numbers from 0: nothing applied yet
  std::uint64_t applied_ = 0;
};

}  // namespace
}  // namespace teleop::hand_sim

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::hand_sim;
  CLI::App cli{"teleop-hand-sim: a SIMULATED SAH hand at the far end of the CAN bus"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  return app::run(cli, argc, argv, "hand-sim", common, [&] {
    const HandSimConfig config = load_config(common.config);
    HandSimComponent sim(config, common.domain);
    sim.run();
    return app::kExitOk;
  });
}
