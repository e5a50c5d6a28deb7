// teleop-hand-server: teleop/hand/command -> CAN setpoint frames to the hand; the hand's
// state frames -> teleop/hand/state, carrying the applied command's seq and origin stamp.
//
// State machine (HandState.status; docs/can-protocol.md has the full table):
//   NO_COMMAND --command--> OK --no command for command_timeout_ms--> STALE_COMMAND (the hand
//   holds its last setpoint) --still none after safe_pose_after_ms--> SAFE_POSE (setpoints
//   ramp to safe_pose_rad at safe_pose_speed_rad_s, then hold) --command--> OK.
//   Any --hand heartbeat lost, or the hand reports a fault--> FAULT --heartbeat back--> the
//   state it would otherwise have.
//   Any --bus-off error frame--> BUS_OFF: nothing is sent --controller restarted (or, with
//   bus_off_recovery auto, bus_off_retry_ms later)--> the state it would otherwise have.
// A command that is not 13 finite joints is refused and counted: the hand holds. Finite
// setpoints beyond the joint limits are saturated and counted.

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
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

using Joints = std::array<double, mapping::kSahJointCount>;

struct HandServerConfig {
  /// Saturation limits per joint, rad: the SAH ranges by default.
  std::array<mapping::Range, mapping::kSahJointCount> joint_limits =
      mapping::JointSpaceConfig::default_sah_joint_ranges();
  double command_timeout_ms = 200.0;         // no command for this long: STALE_COMMAND
  double safe_pose_after_ms = 1000.0;        // stale for this long more: SAFE_POSE
  Joints safe_pose_rad = {};                 // all zero: an open hand, fingers centred
  double safe_pose_speed_rad_s = 0.5;        // ramp speed to the safe pose, rad/s
  double hand_heartbeat_timeout_ms = 500.0;  // no hand heartbeat for this long: FAULT
  double heartbeat_period_ms = 100.0;        // host heartbeat period
  double state_period_ms = 50.0;             // publish at least this often without hand state
  std::string bus_off_recovery = "auto";     // auto: retry after bus_off_retry_ms; manual: never
  double bus_off_retry_ms = 1000.0;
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
  root.get<double>("safe_pose_after_ms", c.safe_pose_after_ms, config::in_range(0.0, 600000.0));
  root.get_array<double, mapping::kSahJointCount>("safe_pose_rad", c.safe_pose_rad,
                                                  config::in_range(-3.2, 3.2));
  root.get<double>("safe_pose_speed_rad_s", c.safe_pose_speed_rad_s, config::in_range(0.01, 10.0));
  root.get<double>("hand_heartbeat_timeout_ms", c.hand_heartbeat_timeout_ms,
                   config::in_range(10.0, 60000.0));
  root.get<double>("heartbeat_period_ms", c.heartbeat_period_ms, config::in_range(1.0, 10000.0));
  root.get<double>("state_period_ms", c.state_period_ms, config::in_range(1.0, 10000.0));
  root.get<std::string>("bus_off_recovery", c.bus_off_recovery, config::one_of({"auto", "manual"}));
  root.get<double>("bus_off_retry_ms", c.bus_off_retry_ms, config::in_range(10.0, 600000.0));
  config::read_bus_config(root.child("can"), c.can);
  root.finish();
  for (std::size_t j = 0; j < mapping::kSahJointCount; ++j) {
    const auto& lim = c.joint_limits[j];
    if (c.safe_pose_rad[j] < lim.min || c.safe_pose_rad[j] > lim.max) {
      // The built-in safe pose (zeros) may need clamping into custom limits; a configured one
      // must be inside them.
      if (root.has("safe_pose_rad")) {
        root.fail("safe_pose_rad[" + std::to_string(j) + "]", std::to_string(c.safe_pose_rad[j]),
                  "a value within [y_min_rad, y_max_rad] of that joint");
      }
      c.safe_pose_rad[j] = std::clamp(c.safe_pose_rad[j], lim.min, lim.max);
    }
  }
  return c;
}

/// --stats FILE: latency per stage inside the server, in ns, for deploy/bench.sh. The stages
/// no topic shows: mapper -> server (one DDS hop, CLOCK_REALTIME stamps), operator -> server,
/// command received -> its CAN frames written, frames written -> the hand's state vector
/// back (the hand's turnaround), state frame received -> teleop/hand/state written
/// (CLOCK_MONOTONIC). Not thread-safe: used under the server's mutex.
class StageTimes {
 public:
  enum Stage { kCommandHop, kOperatorToServer, kCommandToFrames, kHandTurnaround, kFrameToState, kCount };
  static constexpr std::size_t kMaxSamples = 1'000'000;  // per stage: 16 min at 1 kHz
  explicit StageTimes(std::string path) : path_(std::move(path)) {}
  bool enabled() const { return !path_.empty(); }
  void add(Stage stage, std::int64_t ns) {
    if (enabled() && series_[stage].size() < kMaxSamples) series_[stage].push_back(ns);
  }
  /// Writes the JSON object (through a temporary file and a rename) with `extra` members.
  void write(const std::string& extra) const {
    if (!enabled()) return;
    static constexpr const char* kNames[kCount] = {"command_hop", "operator_to_server",
                                                   "command_to_frames", "hand_turnaround",
                                                   "frame_to_state"};
    const std::string tmp = path_ + ".tmp";
    {
      std::ofstream f(tmp, std::ios::trunc);
      f << "{\"component\": \"hand-server\", \"unit\": \"ns\", " << extra << "\"stages\": {";
      for (int k = 0; k < kCount; ++k) {
        f << (k ? ", " : "") << '"' << kNames[k] << "\": [";
        for (std::size_t i = 0; i < series_[k].size(); ++i) f << (i ? "," : "") << series_[k][i];
        f << ']';
      }
      f << "}}\n";
      if (!f.flush()) {
        log::error("cannot write the stage statistics to ", tmp);
        return;
      }
    }
    if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
      log::error("cannot rename ", tmp, " to ", path_);
      return;
    }
    log::info("stage statistics: ", path_);
  }

 private:
  std::string path_;
  std::array<std::vector<std::int64_t>, kCount> series_;
};

class HandServerComponent {
 public:
  HandServerComponent(const HandServerConfig& config, const dds::ParticipantOptions& options,
                      const std::string& stats_path = {})
      : config_(config),
        name_(options.name),
        bus_(can::open_bus(config.can, can::BusEnd::kHost, options.domain)),
        state_assembler_(can::kStateBaseId, mapping::kSahJointCount),
        stage_times_(stats_path),
        participant_(options),
        state_writer_(participant_, dds::kHandState),
        command_reader_(participant_, dds::kHandCommand,
                        [this](const HandCommand& c, const dds::SampleMeta&) { on_command(c); }) {
    for (std::size_t j = 0; j < measured_.size(); ++j) measured_[j] = config_.joint_limits[j].min;
    for (std::size_t j = 0; j < measured_.size(); ++j) {
      const auto& lim = config_.joint_limits[j];
      config_.safe_pose_rad[j] = std::clamp(config_.safe_pose_rad[j], lim.min, lim.max);
    }
  }
  HandServerComponent(const HandServerComponent&) = delete;
  HandServerComponent& operator=(const HandServerComponent&) = delete;

  void run() {
    log::info("driving the hand over ", bus_->describe(), "; ", dds::kHandCommand.name,
              " -> CAN, CAN -> ", dds::kHandState.name, " (QoS: ", participant_.qos_source(), ")");
    const std::int64_t start = monotonic_ns();
    {
      const std::lock_guard lock(mutex_);
      last_hand_heartbeat_ns_ = start;  // the hand gets one timeout to show up
    }
    std::int64_t next_heartbeat = start, next_tick = start;
    while (!shutdown_requested()) {
      if (const auto frame = bus_->receive(2)) on_frame(*frame);
      const std::int64_t now = monotonic_ns();
      if (now >= next_tick) {  // 100 Hz: the safe-pose ramp, bus-off retry, idle states
        tick(now, 0.01);
        next_tick = now + 10 * kNsPerMs;
      }
      if (now >= next_heartbeat) {
        send_heartbeat();
        next_heartbeat = now + ms(config_.heartbeat_period_ms);
      }
    }
    const can::BusCounters bus = bus_->counters();
    log::info("sent ", commands_sent_.load(), " commands (", rejected_.load(), " rejected, ",
              saturated_.load(), " saturated, ", suppressed_.load(), " held back while bus-off, ",
              bus.dropped, " frames dropped); published ", states_published_, " states; ",
              bad_frames_, " bad state frames, ", bus.error_frames, " error frames");
    std::string extra = "\"commands_sent\": " + std::to_string(commands_sent_.load()) + ", ";
    if (const auto d = command_reader_.delay_stats()) {
      log::info("injected delay on ", dds::kHandCommand.name, ": ", dds::describe(*d));
      extra += "\"delay\": {\"released\": " + std::to_string(d->released) +
               ", \"error_mean_ms\": " + std::to_string(d->error_mean_ms) +
               ", \"error_p99_ms\": " + std::to_string(d->error_p99_ms) +
               ", \"error_max_ms\": " + std::to_string(d->error_max_ms) +
               ", \"realtime\": " + (d->realtime ? "true" : "false") + "}, ";
    }
    const std::lock_guard lock(mutex_);
    extra += "\"first_command_state_ns\": " + std::to_string(first_command_state_ns_) + ", ";
    extra += "\"commands_lost\": " + std::to_string(command_seq_gaps_) + ", ";
    stage_times_.write(extra);
  }

 private:
  struct InFlight {
    std::uint64_t command_seq = 0;
    std::int64_t origin_stamp_ns = 0;  // 0 for the server's own safe-pose setpoints
    bool valid = false;
  };
  static std::int64_t ms(double v) { return static_cast<std::int64_t>(v * 1e6); }

  void on_command(const HandCommand& cmd) {
    const std::int64_t received_ns = realtime_ns(), received_mono = monotonic_ns();
    const auto& joints = cmd.joints();
    bool finite = joints.size() == mapping::kSahJointCount;
    for (double v : joints) finite = finite && std::isfinite(v);
    if (!finite) {
      if (rejected_++ % 100 == 0) {
        // Paper 2's mappings command the 12 motors of an ADAPT hand, not this SAH hand.
        const bool adapt = cmd.mode() == MODE_GESTURE || cmd.mode() == MODE_DIRECT;
        log::warn("refused command seq ", cmd.header().seq(), ": ", joints.size(),
                  " joints or a non-finite value (expected ", mapping::kSahJointCount,
                  " finite joints)",
                  adapt ? "; it is a gesture/direct command for a 12-motor ADAPT hand, not "
                          "for this SAH hand"
                        : "",
                  "; the hand holds");
      }
      return;
    }
    Joints setpoint{};
    for (std::size_t j = 0; j < setpoint.size(); ++j) {
      const auto& lim = config_.joint_limits[j];
      setpoint[j] = std::clamp(joints[j], lim.min, lim.max);
      if (setpoint[j] != joints[j]) ++saturated_;
    }
    const std::lock_guard lock(mutex_);
    last_command_ns_ = monotonic_ns();
    if (commands_sent_ > 0 && cmd.header().seq() > last_command_seq_ + 1) {
      command_seq_gaps_ += cmd.header().seq() - last_command_seq_ - 1;  // lost on the way, for --stats
    }
    last_command_seq_ = cmd.header().seq();
    if (send_setpoint(setpoint, {cmd.header().seq(), cmd.header().origin_stamp_ns(), true})) {
      ++commands_sent_;
      stage_times_.add(StageTimes::kCommandHop, received_ns - cmd.header().stamp_ns());
      stage_times_.add(StageTimes::kOperatorToServer, received_ns - cmd.header().origin_stamp_ns());
      stage_times_.add(StageTimes::kCommandToFrames, monotonic_ns() - received_mono);
    }
  }

  /// Requires mutex_. Sends one setpoint vector unless the bus is off.
  bool send_setpoint(const Joints& setpoint, const InFlight& what) {
    if (bus_off_) {
      ++suppressed_;
      return false;
    }
    const auto seq8 = static_cast<std::uint8_t>(next_seq8_++);
    if (can::encode_joints(can::kCommandBaseId, seq8, setpoint, frames_) != can::EncodeStatus::kOk) {
      ++rejected_;
      return false;
    }
    in_flight_[seq8] = what;
    for (const can::Frame& f : frames_) (void)bus_->send(f);  // drops are counted by the bus
    sent_mono_ns_[seq8] = monotonic_ns();
    last_setpoint_ = setpoint;
    return true;
  }

  void on_frame(const can::Frame& frame) {
    const std::lock_guard lock(mutex_);
    const std::int64_t received_mono = monotonic_ns();
    if (frame.is_error()) {
      if (frame.is_bus_off() && !bus_off_) {
        bus_off_ = true;
        bus_off_since_ns_ = monotonic_ns();
        log::error("CAN bus-off: no setpoints are sent until the controller recovers");
      }
      if (frame.is_restarted() && bus_off_) {
        bus_off_ = false;
        log::info("CAN controller restarted: resuming");
      }
      if (frame.is_error_passive() && error_passive_++ % 100 == 0) {
        log::warn("CAN controller error-passive");
      }
      return;
    }
    if (const auto hb = can::decode_heartbeat(can::kHandHeartbeatId, frame)) {
      last_hand_heartbeat_ns_ = monotonic_ns();
      hand_condition_ = static_cast<can::HandCondition>(hb->state);
      return;
    }
    const can::FeedStatus st = state_assembler_.feed(frame);
    if (st == can::FeedStatus::kComplete) {
      measured_ = {};
      std::copy_n(state_assembler_.vector().begin(), measured_.size(), measured_.begin());
      const InFlight& applied = in_flight_[state_assembler_.seq()];
      std::int64_t& sent = sent_mono_ns_[state_assembler_.seq()];
      if (applied.valid && applied.origin_stamp_ns != 0 && sent != 0) {
        stage_times_.add(StageTimes::kHandTurnaround, received_mono - sent);
        sent = 0;  // the first state that answers it; the hand repeats it when idle
      }
      publish_state(applied);
      stage_times_.add(StageTimes::kFrameToState, monotonic_ns() - received_mono);
    } else if (st == can::FeedStatus::kBadLength || st == can::FeedStatus::kOutOfOrder) {
      ++bad_frames_;
    }
  }

  /// Requires mutex_.
  HandStatus status(std::int64_t now) const {
    if (bus_off_) return HAND_BUS_OFF;
    if (now - last_hand_heartbeat_ns_ > ms(config_.hand_heartbeat_timeout_ms) ||
        hand_condition_ == can::HandCondition::kFault) {
      return HAND_FAULT;
    }
    if (last_command_ns_ == 0) return HAND_NO_COMMAND;
    const std::int64_t silent = now - last_command_ns_;
    if (silent > ms(config_.command_timeout_ms + config_.safe_pose_after_ms)) return HAND_SAFE_POSE;
    if (silent > ms(config_.command_timeout_ms)) return HAND_STALE_COMMAND;
    return HAND_OK;
  }

  void tick(std::int64_t now, double dt) {
    const std::lock_guard lock(mutex_);
    if (bus_off_ && config_.bus_off_recovery == "auto" &&
        now - bus_off_since_ns_ > ms(config_.bus_off_retry_ms)) {
      bus_off_ = false;
      log::info("bus-off: retrying after ", config_.bus_off_retry_ms, " ms");
    }
    if (status(now) == HAND_SAFE_POSE && last_setpoint_ != config_.safe_pose_rad) {
      Joints next = last_setpoint_;
      const double step = config_.safe_pose_speed_rad_s * dt;
      for (std::size_t j = 0; j < next.size(); ++j) {
        next[j] += std::clamp(config_.safe_pose_rad[j] - next[j], -step, step);
      }
      send_setpoint(next, {last_command_seq_, 0, true});
    }
    if (now - last_state_published_ns_ > ms(config_.state_period_ms)) {
      publish_state(InFlight{last_command_seq_, 0, false});  // nothing from the hand lately
    }
  }

  /// Requires mutex_.
  void publish_state(const InFlight& applied) {
    const std::int64_t now = monotonic_ns();
    last_state_published_ns_ = now;
    HandState s;
    s.header().seq(states_published_++);
    s.header().stamp_ns(realtime_ns());
    s.header().origin_stamp_ns(applied.valid ? applied.origin_stamp_ns : 0);
    s.header().source(name_);
    s.status(status(now));
    s.applied_command_seq(applied.command_seq);
    s.joints(std::vector<double>(measured_.begin(), measured_.end()));
    const dds::FollowedWriter followed = command_reader_.followed();  // docs/qos.md: ownership
    s.command_source(followed.source);
    s.command_writers(static_cast<std::uint32_t>(followed.writers));
    if (!state_writer_.write(s)) log::warn("hand state write failed");
    if (applied.valid && applied.origin_stamp_ns != 0 && first_command_state_ns_ == 0) {
      first_command_state_ns_ = s.header().stamp_ns();  // start-up, for --stats
    }
  }

  void send_heartbeat() {
    const std::lock_guard lock(mutex_);
    const HandStatus st = status(monotonic_ns());
    const can::HostState host = st == HAND_OK               ? can::HostState::kCommanding
                                : st == HAND_STALE_COMMAND ? can::HostState::kHolding
                                : st == HAND_SAFE_POSE     ? can::HostState::kSafePose
                                                           : can::HostState::kIdle;
    if (bus_off_) return;
    (void)bus_->send(can::encode_heartbeat(
        can::kHostHeartbeatId, {heartbeat_counter_++, static_cast<std::uint8_t>(host), 0}));
  }

  HandServerConfig config_;
  std::string name_;
  std::unique_ptr<can::Bus> bus_;
  // Everything below up to the DDS entities is under mutex_ (DDS thread and main loop).
  std::mutex mutex_;
  can::SegmentAssembler state_assembler_;
  std::vector<can::Frame> frames_;
  std::array<InFlight, 256> in_flight_{};  // by 8-bit CAN sequence number
  std::array<std::int64_t, 256> sent_mono_ns_{};  // when each one's frames were written
  StageTimes stage_times_;
  std::uint64_t command_seq_gaps_ = 0;       // commands missing between two received ones
  std::int64_t first_command_state_ns_ = 0;  // CLOCK_REALTIME of the first state with a command
  Joints last_setpoint_{};
  Joints measured_{};
  unsigned next_seq8_ = 0;
  std::int64_t last_command_ns_ = 0;  // CLOCK_MONOTONIC; 0: none yet
  std::uint64_t last_command_seq_ = 0;
  std::int64_t last_hand_heartbeat_ns_ = 0;
  std::int64_t last_state_published_ns_ = 0;
  can::HandCondition hand_condition_ = can::HandCondition::kOk;
  bool bus_off_ = false;
  std::int64_t bus_off_since_ns_ = 0;
  std::uint64_t error_passive_ = 0, bad_frames_ = 0, states_published_ = 0;
  std::uint8_t heartbeat_counter_ = 0;
  std::atomic<std::uint64_t> commands_sent_{0}, rejected_{0}, saturated_{0}, suppressed_{0};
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
  std::string stats;
  cli.add_option("--stats", stats,
                 "at exit, write the latency of each stage inside the server (JSON, ns) to FILE");
  return app::run(cli, argc, argv, "hand-server", common, [&] {
    const HandServerConfig config = load_config(common.config);
    HandServerComponent server(config, {common.domain, common.qos,
                                        app::instance_name(common, "hand-server")}, stats);
    server.run();
    return app::kExitOk;
  });
}
