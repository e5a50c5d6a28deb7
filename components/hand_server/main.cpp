// teleop-hand-server: teleop/hand/command -> CAN setpoint frames to the hand; the hand's
// state frames -> teleop/hand/state, carrying the applied command's seq and origin stamp.
//
// States (published in HandState.status):
//   NO_COMMAND --command--> OK --no command for command_timeout_ms--> STALE_COMMAND
//   (the hand holds its last setpoint) --command--> OK;  any --hand heartbeat lost--> FAULT
//   --heartbeat back--> the state it would otherwise have.

#include <array>
#include <atomic>
#include <mutex>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/can/bus_config.hpp"
#include "teleop/can/codec.hpp"
#include "teleop/config/bus_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/mapping/joint_space.hpp"

namespace teleop::hand_server {
namespace {

struct HandServerConfig {
  /// Saturation limits per joint, rad: the SAH ranges by default.
  std::array<mapping::Range, mapping::kSahJointCount> joint_limits =
      mapping::JointSpaceConfig::default_sah_joint_ranges();
  double command_timeout_ms = 200.0;         // no command for this long: STALE_COMMAND
  double hand_heartbeat_timeout_ms = 500.0;  // no hand heartbeat for this long: FAULT
  double heartbeat_period_ms = 100.0;        // host heartbeat period
  can::BusConfig can;
};

HandServerConfig load_config(const std::string& path) {
  HandServerConfig c;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  std::vector<double> lo, hi;
  for (const auto& r : c.joint_limits) {
    lo.push_back(r.min);
    hi.push_back(r.max);
  }
  root.get_list<double>("y_min_rad", lo, mapping::kSahJointCount, config::in_range(-3.2, 3.2));
  root.get_list<double>("y_max_rad", hi, mapping::kSahJointCount, config::in_range(-3.2, 3.2));
  for (std::size_t j = 0; j < mapping::kSahJointCount; ++j) {
    if (!(lo[j] < hi[j])) {
      root.fail("y_min_rad[" + std::to_string(j) + "]", std::to_string(lo[j]), "y_min < y_max");
    }
    c.joint_limits[j] = {lo[j], hi[j]};
  }
  root.get<double>("command_timeout_ms", c.command_timeout_ms, config::in_range(1.0, 60000.0));
  root.get<double>("hand_heartbeat_timeout_ms", c.hand_heartbeat_timeout_ms,
                   config::in_range(10.0, 60000.0));
  root.get<double>("heartbeat_period_ms", c.heartbeat_period_ms, config::in_range(1.0, 10000.0));
  config::read_bus_config(root.child("can"), c.can);
  root.finish();
  return c;
}

class HandServerComponent {
 public:
  HandServerComponent(const HandServerConfig& config, const dds::ParticipantOptions& options)
      : config_(config),
        name_(options.name),
        bus_(can::open_bus(config.can, can::BusEnd::kHost, options.domain)),
        state_assembler_(can::kStateBaseId, mapping::kSahJointCount),
        participant_(options),
        state_writer_(participant_, dds::kHandState),
        command_reader_(participant_, dds::kHandCommand,
                        [this](const HandCommand& c, const dds::SampleMeta&) { on_command(c); }) {
  }
  HandServerComponent(const HandServerComponent&) = delete;
  HandServerComponent& operator=(const HandServerComponent&) = delete;

  void run() {
    log::info("driving the hand over ", bus_->describe(), "; ", dds::kHandCommand.name, " -> CAN, ",
              "CAN -> ", dds::kHandState.name, " (QoS: ", participant_.qos_source(), ")");
    std::int64_t next_heartbeat = monotonic_ns();
    last_hand_heartbeat_ns_ = next_heartbeat;  // the hand gets one timeout to show up
    while (!shutdown_requested()) {
      if (const auto frame = bus_->receive(5)) on_frame(*frame);
      const std::int64_t now = monotonic_ns();
      if (now >= next_heartbeat) {
        send_heartbeat();
        next_heartbeat = now + static_cast<std::int64_t>(config_.heartbeat_period_ms * 1e6);
      }
    }
    log::info("sent ", commands_sent_.load(), " commands (", rejected_.load(), " rejected, ",
              saturated_.load(), " saturated, ", frames_dropped_.load(),
              " frames dropped); published ", states_published_, " states");
    if (const auto d = command_reader_.delay_stats()) {
      log::info("injected delay on ", dds::kHandCommand.name, ": ", dds::describe(*d));
    }
  }

 private:
  struct InFlight {
    std::uint64_t command_seq = 0;
    std::int64_t origin_stamp_ns = 0;
    bool valid = false;
  };

  void on_command(const HandCommand& cmd) {
    const auto& joints = cmd.joints();
    bool finite = joints.size() == mapping::kSahJointCount;
    for (double v : joints) finite = finite && std::isfinite(v);
    if (!finite) {
      if (rejected_++ % 100 == 0) {
        log::warn("rejected command seq ", cmd.header().seq(), ": ", joints.size(),
                  " joints or a non-finite value (expected ", mapping::kSahJointCount,
                  " finite joints); holding the last setpoint");
      }
      return;
    }
    std::array<double, mapping::kSahJointCount> setpoint{};
    for (std::size_t j = 0; j < setpoint.size(); ++j) {
      const auto& lim = config_.joint_limits[j];
      setpoint[j] = std::clamp(joints[j], lim.min, lim.max);
      if (setpoint[j] != joints[j]) ++saturated_;
    }
    const std::lock_guard lock(send_mutex_);
    const auto seq8 = static_cast<std::uint8_t>(next_seq8_++);
    if (can::encode_joints(can::kCommandBaseId, seq8, setpoint, frames_) != can::EncodeStatus::kOk) {
      ++rejected_;
      return;
    }
    {
      const std::lock_guard in_flight_lock(in_flight_mutex_);
      in_flight_[seq8] = {cmd.header().seq(), cmd.header().origin_stamp_ns(), true};
    }
    for (const can::Frame& f : frames_) {
      if (bus_->send(f) != can::SendStatus::kSent) ++frames_dropped_;
    }
    ++commands_sent_;
    last_command_ns_ = monotonic_ns();
  }

  void on_frame(const can::Frame& frame) {
    if (frame.id == can::kHandHeartbeatId) {
      last_hand_heartbeat_ns_ = monotonic_ns();
      return;
    }
    const can::FeedStatus st = state_assembler_.feed(frame);
    if (st == can::FeedStatus::kComplete) {
      publish_state();
    } else if (st == can::FeedStatus::kBadLength || st == can::FeedStatus::kOutOfOrder) {
      ++bad_frames_;
    }
  }

  HandStatus status() const {
    const std::int64_t now = monotonic_ns();
    const std::int64_t hb = last_hand_heartbeat_ns_.load();
    if (now - hb > static_cast<std::int64_t>(config_.hand_heartbeat_timeout_ms * 1e6)) {
      return HAND_FAULT;
    }
    const std::int64_t last = last_command_ns_.load();
    if (last == 0) return HAND_NO_COMMAND;
    if (now - last > static_cast<std::int64_t>(config_.command_timeout_ms * 1e6)) {
      return HAND_STALE_COMMAND;
    }
    return HAND_OK;
  }

  void publish_state() {
    InFlight applied;
    {
      const std::lock_guard lock(in_flight_mutex_);
      applied = in_flight_[state_assembler_.seq()];
    }
    HandState s;
    s.header().seq(states_published_++);
    s.header().stamp_ns(realtime_ns());
    s.header().origin_stamp_ns(applied.valid ? applied.origin_stamp_ns : 0);
    s.header().source(name_);
    s.status(status());
    s.applied_command_seq(applied.command_seq);
    s.joints(state_assembler_.vector());
    if (!state_writer_.write(s)) log::warn("hand state write failed");
  }

  void send_heartbeat() {
    can::Frame hb;
    hb.id = can::kHostHeartbeatId;
    hb.dlc = 1;
    hb.data[0] = static_cast<std::uint8_t>(heartbeat_counter_++);
    const std::lock_guard lock(send_mutex_);
    if (bus_->send(hb) != can::SendStatus::kSent) ++frames_dropped_;
  }

  HandServerConfig config_;
  std::string name_;
  std::unique_ptr<can::Bus> bus_;
  can::SegmentAssembler state_assembler_;     // main loop thread only
  std::mutex send_mutex_;                     // serialises frames of one command on the bus
  std::vector<can::Frame> frames_;            // under send_mutex_
  unsigned next_seq8_ = 0;                    // under send_mutex_
  std::mutex in_flight_mutex_;
  std::array<InFlight, 256> in_flight_{};     // by 8-bit CAN sequence; under in_flight_mutex_
  std::atomic<std::int64_t> last_command_ns_{0};
  std::atomic<std::int64_t> last_hand_heartbeat_ns_{0};
  std::atomic<std::uint64_t> commands_sent_{0}, rejected_{0}, saturated_{0}, frames_dropped_{0};
  std::uint64_t bad_frames_ = 0;
  std::uint64_t states_published_ = 0;
  unsigned heartbeat_counter_ = 0;
  dds::Participant participant_;
  dds::Writer<HandStatePubSubType> state_writer_;
  dds::Reader<HandCommandPubSubType> command_reader_;  // last: calls into everything above
};

}  // namespace
}  // namespace teleop::hand_server

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::hand_server;
  CLI::App cli{"teleop-hand-server: teleop/hand/command -> CAN -> teleop/hand/state"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  return app::run(cli, argc, argv, "hand-server", common, [&] {
    const HandServerConfig config = load_config(common.config);
    HandServerComponent server(config, {common.domain, common.qos,
                                        app::instance_name(common, "hand-server")});
    server.run();
    return app::kExitOk;
  });
}
