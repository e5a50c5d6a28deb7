// teleop-hand-server: teleop/hand/command -> CAN setpoint frames to the hand; the hand's
// state frames -> teleop/hand/state, carrying the applied command's seq and origin stamp.
// The hand is a profile (--hand sah|adapt|FILE, docs/hands.md; the SAH by default). The state
// machine is teleop::hand::HandServerCore (docs/can-protocol.md has the table); this
// component is the flags, the configuration, DDS, the bus and the loop around it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "stage_times.hpp"
#include "teleop/app/app.hpp"
#include "teleop/can/bus_config.hpp"
#include "teleop/can/codec.hpp"
#include "teleop/config/bus_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/hand/hand_server_core.hpp"
#include "teleop/hand/profile.hpp"

namespace teleop::hand_server {
namespace {

struct HandServerConfig {
  hand::HandServerCoreConfig core;
  can::BusConfig can;
};

/// The keys in rad that override the profile's limits, safe pose and ramp speed: for a
/// profile in rad only (its own file holds another hand's).
void read_rad_overrides(config::ConfigNode& root, hand::HandProfile& p) {
  const std::size_t n = p.joint_count();
  if (p.units != hand::JointUnits::kRad) {
    for (const char* key : {"y_min_rad", "y_max_rad", "safe_pose_rad", "safe_pose_speed_rad_s"}) {
      if (root.has(key)) {
        root.fail(key, "a value in rad",
                  "no rad key for hand profile '" + p.name +
                      "' (motor units): its limits, safe pose and ramp speed are in its profile "
                      "(--hand FILE, docs/hands.md)");
      }
    }
    return;
  }
  std::vector<double> lo, hi, safe;
  for (const auto& j : p.joints) {
    lo.push_back(j.range.min);
    hi.push_back(j.range.max);
    safe.push_back(j.safe);
  }
  root.get_list<double>("y_min_rad", lo, n, config::in_range(-3.2, 3.2));
  root.get_list<double>("y_max_rad", hi, n, config::in_range(-3.2, 3.2));
  for (std::size_t j = 0; j < n; ++j) {
    if (!(lo[j] < hi[j])) {
      root.fail("y_min_rad[" + std::to_string(j) + "]", std::to_string(lo[j]), "y_min < y_max");
    }
    p.joints[j].range = {lo[j], hi[j]};
  }
  root.get_list<double>("safe_pose_rad", safe, n, config::in_range(-3.2, 3.2));
  for (std::size_t j = 0; j < n; ++j) {
    const hand::Range& lim = p.joints[j].range;
    if (safe[j] < lim.min || safe[j] > lim.max) {
      // The profile's safe pose may need clamping into custom limits; a configured one must
      // be inside them.
      if (root.has("safe_pose_rad")) {
        root.fail("safe_pose_rad[" + std::to_string(j) + "]", std::to_string(safe[j]),
                  "a value within [y_min_rad, y_max_rad] of that joint (" + p.joints[j].name + ")");
      }
      safe[j] = std::clamp(safe[j], lim.min, lim.max);
    }
    p.joints[j].safe = safe[j];
  }
  root.get<double>("safe_pose_speed_rad_s", p.safe_pose_speed, config::in_range(0.01, 10.0));
}

HandServerConfig load_config(const std::string& path, const hand::HandProfile& profile) {
  HandServerConfig config;
  config.core.profile = profile;
  if (path.empty()) return config;
  hand::HandServerCoreConfig& c = config.core;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  read_rad_overrides(root, c.profile);
  root.get<double>("command_timeout_ms", c.command_timeout_ms, config::in_range(1.0, 60000.0));
  root.get<double>("safe_pose_after_ms", c.safe_pose_after_ms, config::in_range(0.0, 600000.0));
  root.get<double>("hand_heartbeat_timeout_ms", c.hand_heartbeat_timeout_ms,
                   config::in_range(10.0, 60000.0));
  // At most 200 ms: a hand holds after host_timeout_ms (500 ms) without one; two may be lost.
  root.get<double>("heartbeat_period_ms", c.heartbeat_period_ms, config::in_range(1.0, 200.0));
  root.get<double>("state_period_ms", c.state_period_ms, config::in_range(1.0, 10000.0));
  root.get<double>("apply_timeout_ms", c.apply_timeout_ms, config::in_range(1.0, 60000.0));
  std::string recovery = "auto";
  root.get<std::string>("bus_off_recovery", recovery, config::one_of({"auto", "manual"}));
  c.bus_off_recovery =
      recovery == "auto" ? hand::BusOffRecovery::kAuto : hand::BusOffRecovery::kManual;
  root.get<double>("bus_off_retry_ms", c.bus_off_retry_ms, config::in_range(10.0, 600000.0));
  config::read_bus_config(root.child("can"), config.can);
  root.finish();
  if (const auto problem = hand::check_hand_profile(c.profile)) {
    // The rad keys moved a limit beyond what the profile's CAN scale carries.
    root.fail(problem->key, problem->value, problem->expected);
  }
  return config;
}

/// What a hand heartbeat announced, for the mismatch error.
std::string describe_announcement(const hand::HandServerCore::HandAnnouncement& a) {
  if (a.profile_id == can::kNoProfile) {
    return "no profile (a hand that predates profiles, taken for an SAH: id 1, 13 joints)";
  }
  const auto name = hand::builtin_hand_profile_name(a.profile_id);
  return "profile " + (name ? "'" + *name + "' " : std::string("")) + "(id " +
         std::to_string(a.profile_id) + ", " + std::to_string(a.joint_count) + " joints" +
         (name ? "" : "; not a built-in profile") + ")";
}

/// A nonzero host session number, almost surely not the previous run's.
std::uint32_t new_session() {
  std::random_device random;
  std::uint32_t session = 0;
  while (session == can::kNoSession) session = random();
  return session;
}

class HandServerComponent : private hand::HandServerSink {
 public:
  HandServerComponent(const HandServerConfig& config, const dds::ParticipantOptions& options,
                      const std::string& stats_path = {})
      : name_(options.name),
        bus_(can::open_bus(config.can, can::BusEnd::kHost, options.domain)),
        core_(config.core, new_session(), monotonic_ns(), *this),
        commit_id_(
            can::kCommandBaseId +
            static_cast<std::uint32_t>(can::segment_count(config.core.profile.joint_count())) - 1),
        stage_times_(stats_path),
        participant_(options),
        state_writer_(participant_, dds::kHandState),
        command_reader_(participant_, dds::kHandCommand,
                        [this](const HandCommand& c, const dds::SampleMeta&) { on_command(c); }) {}
  HandServerComponent(const HandServerComponent&) = delete;
  HandServerComponent& operator=(const HandServerComponent&) = delete;

  void run() {
    log::info("driving the hand over ", bus_->describe(), " (host session ", core_.session(),
              "); hand profile ", core_.config().profile.describe(), "; ", dds::kHandCommand.name,
              " -> CAN, CAN -> ", dds::kHandState.name, " (QoS: ", participant_.qos_source(), ")");
    std::int64_t next_tick = monotonic_ns();
    while (!shutdown_requested()) {
      if (const auto frame = bus_->receive(2)) on_frame(*frame);
      const std::int64_t now = monotonic_ns();
      if (now >= next_tick) {  // 100 Hz: heartbeats, the safe-pose ramp, bus-off retry, idle states
        tick(now);
        next_tick = now + 10 * kNsPerMs;
      }
    }
    const std::lock_guard lock(mutex_);
    const hand::HandServerCounters& n = core_.counters();
    const can::BusCounters bus = bus_->counters();
    log::info("sent ", n.commands_sent, " commands (", n.refused, " rejected, ", n.saturated,
              " saturated, ", n.held_back, " held back while bus-off, ", n.held_back_other_host,
              " held back for another host on the bus, ", n.held_back_hand,
              " held back for want of a hand of profile '", core_.config().profile.name, "', ",
              bus.dropped, " frames dropped); published ", n.states_published, " states; ",
              n.bad_frames, " bad state frames, ", bus.error_frames, " error frames");
    std::string extra = "\"hand_profile\": \"" + core_.config().profile.name + "\", ";
    extra += "\"commands_sent\": " + std::to_string(n.commands_sent) + ", ";
    extra += "\"refused\": " + std::to_string(n.refused) + ", ";
    extra += "\"held_back_hand\": " + std::to_string(n.held_back_hand) + ", ";
    if (const auto d = command_reader_.delay_stats()) {
      log::info("injected delay on ", dds::kHandCommand.name, ": ", dds::describe(*d));
      extra += "\"delay\": {\"released\": " + std::to_string(d->released) +
               ", \"error_mean_ms\": " + std::to_string(d->error_mean_ms) +
               ", \"error_p99_ms\": " + std::to_string(d->error_p99_ms) +
               ", \"error_max_ms\": " + std::to_string(d->error_max_ms) +
               ", \"realtime\": " + (d->realtime ? "true" : "false") + "}, ";
    }
    extra += "\"first_command_state_ns\": " + std::to_string(first_command_state_ns_) + ", ";
    extra += "\"commands_lost\": " + std::to_string(command_seq_gaps_) + ", ";
    stage_times_.write(extra);
  }

 private:
  void on_command(const HandCommand& cmd) {
    const std::int64_t received_ns = realtime_ns(), received_mono = monotonic_ns();
    const std::lock_guard lock(mutex_);
    const hand::CommandMode mode = hand::command_mode_of(static_cast<std::uint32_t>(cmd.mode()));
    const hand::CommandResult result = core_.command(
        {cmd.header().seq(), cmd.header().origin_stamp_ns(), mode, cmd.joints()}, monotonic_ns());
    if (result == hand::CommandResult::kRefused || result == hand::CommandResult::kRefusedMode) {
      if ((core_.counters().refused - 1) % 100 == 0) log_refusal(cmd, mode, result);
      return;
    }
    if (have_valid_seq_ && cmd.header().seq() > last_valid_seq_ + 1) {
      command_seq_gaps_ += cmd.header().seq() - last_valid_seq_ - 1;  // lost on the way
    }
    have_valid_seq_ = true;
    last_valid_seq_ = cmd.header().seq();
    if (result == hand::CommandResult::kHeldBackOtherHost &&
        core_.counters().held_back_other_host % 1000 == 1) {
      log::error("another host (session ", *core_.other_host_session(),
                 ") is on the CAN bus: sending no setpoints while its heartbeats are seen (",
                 core_.counters().held_back_other_host, " commands held back so far); stop it");
    }
    if (result == hand::CommandResult::kSent) {
      // The source whose commands the hand is sent (a refused owner's are not applied).
      applied_source_ = command_reader_.followed().source;
      stage_times_.add(StageTimes::kCommandHop, received_ns - cmd.header().stamp_ns());
      stage_times_.add(StageTimes::kOperatorToServer, received_ns - cmd.header().origin_stamp_ns());
      stage_times_.add(StageTimes::kCommandToFrames, monotonic_ns() - received_mono);
    }
  }

  /// One line: what was refused, what this hand takes, and which hand the command was for.
  /// Requires mutex_.
  void log_refusal(const HandCommand& cmd, hand::CommandMode mode, hand::CommandResult result) {
    const hand::HandProfile& p = core_.config().profile;
    bool finite = true;
    for (double v : cmd.joints()) finite = finite && std::isfinite(v);
    std::string what =
        std::to_string(cmd.joints().size()) + " values" + (finite ? "" : ", not all finite");
    std::string hint;
    for (const char* other : {"sah", "adapt"}) {
      const auto q = hand::builtin_hand_profile(other);
      if (q->name != p.name && q->joint_count() == cmd.joints().size() && q->accepts(mode)) {
        hint = "; it is a command for the '" + q->name + "' hand: start this server with --hand " +
               q->name;
      }
    }
    log::warn("refused command seq ", cmd.header().seq(), " (mode ", hand::command_mode_name(mode),
              ", ", what, "): hand profile ", p.describe(), " takes ", p.joint_count(),
              " finite values",
              result == hand::CommandResult::kRefusedMode ? ", not this mode" : "", hint,
              "; the hand holds (", core_.counters().refused, " refused so far)");
  }

  void on_frame(const can::Frame& frame) {
    const std::lock_guard lock(mutex_);
    frame_received_mono_ = monotonic_ns();
    const bool was_off = core_.bus_off();
    const std::uint64_t passive = core_.counters().error_passive;
    core_.on_frame(frame, frame_received_mono_);
    log_bus_transition(was_off, "CAN controller restarted: resuming");
    log_profile_check();
    if (core_.counters().error_passive != passive && passive % 100 == 0) {
      log::warn("CAN controller error-passive");
    }
    frame_received_mono_ = 0;
  }

  void tick(std::int64_t now) {
    const std::lock_guard lock(mutex_);
    const bool was_off = core_.bus_off();
    core_.tick(now);
    log_bus_transition(was_off, "bus-off: retrying after " +
                                    std::to_string(core_.config().bus_off_retry_ms) + " ms");
  }

  /// Once per change of what the hand announces: a mismatch is an error (FAULT, no setpoint).
  /// Requires mutex_.
  void log_profile_check() {
    const auto a = core_.hand_announcement();
    if (!a || (logged_announcement_ && logged_announcement_->profile_id == a->profile_id &&
               logged_announcement_->joint_count == a->joint_count)) {
      return;
    }
    logged_announcement_ = a;
    const hand::HandProfile& p = core_.config().profile;
    if (core_.hand_matches_profile()) {
      log::info("the hand announces ", describe_announcement(*a), ": it matches hand profile '",
                p.name, "'");
      return;
    }
    const auto name = hand::builtin_hand_profile_name(a->profile_id);
    log::error("hand profile mismatch: this server drives hand profile ", p.describe(),
               " but the hand on the bus announces ", describe_announcement(*a),
               ": FAULT, no setpoint is sent; start the server with --hand ",
               a->profile_id == can::kNoProfile ? "sah"
               : name                           ? *name
                                                : "FILE (that hand's profile)");
  }

  /// Requires mutex_.
  void log_bus_transition(bool was_off, const std::string& resumed) {
    if (!was_off && core_.bus_off()) {
      log::error("CAN bus-off: no setpoints are sent until the controller recovers");
    } else if (was_off && !core_.bus_off()) {
      log::info(resumed);
    }
  }

  // hand::HandServerSink, called by core_ under mutex_.
  void send(const can::Frame& frame) override {
    (void)bus_->send(frame);  // drops are counted by the bus
    if (frame.id == commit_id_) sent_mono_ns_[frame.data[0]] = monotonic_ns();
  }

  void publish(const hand::HandStateReport& r) override {
    if (r.from_hand && r.origin_stamp_ns != 0 && frame_received_mono_ != 0) {
      std::int64_t& sent = sent_mono_ns_[r.can_seq];
      if (sent != 0) {
        stage_times_.add(StageTimes::kHandTurnaround, frame_received_mono_ - sent);
        sent = 0;  // the first state that answers it; the hand repeats it when idle
      }
    }
    HandState s;
    s.header().seq(states_published_++);
    s.header().stamp_ns(realtime_ns());
    s.header().origin_stamp_ns(r.origin_stamp_ns);
    s.header().source(name_);
    s.status(static_cast<HandStatus>(r.status));
    s.applied_command_seq(r.applied_command_seq);
    s.joints(std::vector<double>(r.joints.begin(), r.joints.end()));
    const dds::FollowedWriter followed = command_reader_.followed();  // docs/qos.md: ownership
    s.command_source(applied_source_);
    s.command_writers(static_cast<std::uint32_t>(followed.writers));
    if (!state_writer_.write(s)) log::warn("hand state write failed");
    if (r.origin_stamp_ns != 0 && first_command_state_ns_ == 0) {
      first_command_state_ns_ = s.header().stamp_ns();  // start-up, for --stats
    }
    if (r.from_hand && frame_received_mono_ != 0) {
      stage_times_.add(StageTimes::kFrameToState, monotonic_ns() - frame_received_mono_);
    }
  }

  std::string name_;
  std::unique_ptr<can::Bus> bus_;
  // Everything below up to the DDS entities is under mutex_ (DDS thread and main loop).
  std::mutex mutex_;
  hand::HandServerCore core_;
  // The last setpoint segment, the commit: when a setpoint's frames were all written.
  std::uint32_t commit_id_;
  std::optional<hand::HandServerCore::HandAnnouncement> logged_announcement_;
  StageTimes stage_times_;
  std::array<std::int64_t, 256> sent_mono_ns_{};  // when each setpoint's frames were written
  std::int64_t frame_received_mono_ = 0;          // of the frame being handled; 0: none
  bool have_valid_seq_ = false;
  std::uint64_t last_valid_seq_ = 0;
  std::uint64_t command_seq_gaps_ = 0;       // commands missing between two received ones
  std::int64_t first_command_state_ns_ = 0;  // CLOCK_REALTIME of the first state with a command
  std::uint64_t states_published_ = 0;
  std::string applied_source_;  // header.source of the last command sent to the hand
  dds::Participant participant_;
  dds::Writer<HandStatePubSubType> state_writer_;
  dds::Reader<HandCommandPubSubType> command_reader_;  // last: calls into everything above
};

// The core's statuses are the IDL's, value for value.
static_assert(static_cast<int>(hand::HandServerStatus::kNoCommand) == HAND_NO_COMMAND);
static_assert(static_cast<int>(hand::HandServerStatus::kOk) == HAND_OK);
static_assert(static_cast<int>(hand::HandServerStatus::kStaleCommand) == HAND_STALE_COMMAND);
static_assert(static_cast<int>(hand::HandServerStatus::kSafePose) == HAND_SAFE_POSE);
static_assert(static_cast<int>(hand::HandServerStatus::kFault) == HAND_FAULT);
static_assert(static_cast<int>(hand::HandServerStatus::kBusOff) == HAND_BUS_OFF);
static_assert(static_cast<int>(hand::HandServerStatus::kUnconfirmed) == HAND_UNCONFIRMED);
// And the command modes the IDL's mapping modes.
static_assert(static_cast<int>(hand::CommandMode::kJoint) == MODE_JOINT);
static_assert(static_cast<int>(hand::CommandMode::kPose) == MODE_POSE);
static_assert(static_cast<int>(hand::CommandMode::kGesture) == MODE_GESTURE);
static_assert(static_cast<int>(hand::CommandMode::kDirect) == MODE_DIRECT);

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
  std::string hand_profile;
  cli.add_option("--hand", hand_profile,
                 "the hand: a built-in profile (sah, the default; adapt) or a profile file "
                 "(config/hands/*.yaml, docs/hands.md)");
  return app::run(cli, argc, argv, "hand-server", common, [&] {
    const HandServerConfig config =
        load_config(common.config, config::resolve_hand_profile(hand_profile));
    HandServerComponent server(
        config, {common.domain, common.qos, app::instance_name(common, "hand-server")}, stats);
    server.run();
    return app::kExitOk;
  });
}
