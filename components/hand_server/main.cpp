// teleop-hand-server: teleop/hand/command -> setpoints to the hand's hardware; its measured
// joints -> teleop/hand/state, carrying the applied command's seq and origin stamp. The hand
// is a profile (--hand sah|adapt|FILE, docs/hands.md; the SAH by default). The state machine
// and the setpoint limits are teleop::hand::HandController (docs/can-protocol.md has the
// table), the hardware a teleop::hardware::HandHardware (docs/hardware.md); this component is
// the flags, the configuration, DDS and the loop around them.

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
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/hand/can_hand.hpp"
#include "teleop/hand/hand_controller.hpp"
#include "teleop/hand/hand_server_config.hpp"
#include "teleop/hand_backends/hand_backends.hpp"
#include "teleop/hardware/hardware.hpp"
#include "teleop/hand/profile.hpp"

namespace teleop::hand_server {
namespace {

struct HandServerConfig : hand::HandServerConfig {
  hand_backends::HandHardwareChoice hardware;  // the profile's hardware: section (docs/hardware.md)
  std::string device;                          // --device: the Dynamixel chain's port
};

/// A nonzero host session number, almost surely not the previous run's.
std::uint32_t new_session() {
  std::random_device random;
  std::uint32_t session = 0;
  while (session == can::kNoSession) session = random();
  return session;
}

class HandServerComponent : private hand::HandStateSink, private hardware::HandMeasurementSink {
 public:
  HandServerComponent(const HandServerConfig& config, const dds::ParticipantOptions& options,
                      const std::string& stats_path = {})
      : name_(options.name),
        hardware_(hand_backends::make_hand_hardware(
            config.hardware, config.controller.profile,
            {config.can, config.can_hand, options.domain, new_session(), config.device})),
        controller_(config.controller, activated(*hardware_), monotonic_ns(), *this),
        stage_times_(stats_path),
        participant_(options),
        state_writer_(participant_, dds::kHandState),
        command_reader_(participant_, dds::kHandCommand,
                        [this](const HandCommand& c, const dds::SampleMeta&) { on_command(c); }) {}
  HandServerComponent(const HandServerComponent&) = delete;
  HandServerComponent& operator=(const HandServerComponent&) = delete;
  ~HandServerComponent() override { hardware_->deactivate(); }

  void run() {
    log::info("driving ", hardware_->describe(), "; hand profile ", profile().describe(),
              "; setpoints at most ", profile().max_command_rate_hz,
              " a second, each joint at most its max_speed (docs/hands.md); ",
              dds::kHandCommand.name, " -> hand, hand -> ", dds::kHandState.name,
              " (QoS: ", participant_.qos_source(), ")");
    std::int64_t next_tick = monotonic_ns();
    while (!shutdown_requested()) {
      // Wake for the pending command's rate token, at the latest every 2 ms.
      std::chrono::microseconds wait{2000};
      {
        const std::lock_guard lock(mutex_);
        if (const auto due = controller_.next_poll_ns()) {
          const std::int64_t left_us = (*due - monotonic_ns()) / 1000;
          wait = std::chrono::microseconds(std::clamp<std::int64_t>(left_us, 0, 2000));
        }
      }
      hardware_->cycle(monotonic_ns(), wait, *this);  // measurements: on_measurement()
      const std::int64_t now = monotonic_ns();
      const std::lock_guard lock(mutex_);
      poll(now);
      if (now >= next_tick) {  // 100 Hz: the safe-pose ramp, idle states, health changes
        controller_.tick(now);
        record_written(now);
        log_health(now);
        next_tick = now + 10 * kNsPerMs;
      }
    }
    const std::lock_guard lock(mutex_);
    const hand::HandControllerCounters& n = controller_.counters();
    const std::string summary = hardware_->summary();
    log::info("sent ", n.commands_sent, " commands (", n.refused, " rejected, ", n.saturated,
              " saturated, ", n.speed_limited, " speed-limited, ", n.rate_dropped,
              " dropped by the rate limit of ", profile().max_command_rate_hz, " Hz, ",
              controller_.next_poll_ns() ? 1 : 0, " pending at exit, ", n.held_back, " held back while bus-off, ", n.held_back_fault,
              " held back while the hand was at fault, ", n.held_back_other_host,
              " held back for another host, ", n.held_back_hand,
              " held back before the hand was ready, ", n.held_back_no_state,
              " held back before the hand reported its joints); published ",
              n.states_published, " states", summary.empty() ? "" : "; ", summary);
    std::string extra = "\"hand_profile\": \"" + profile().name + "\", ";
    extra += "\"commands_sent\": " + std::to_string(n.commands_sent) + ", ";
    extra += "\"refused\": " + std::to_string(n.refused) + ", ";
    extra += "\"held_back_hand\": " + std::to_string(n.held_back_hand) + ", ";
    extra += "\"held_back_fault\": " + std::to_string(n.held_back_fault) + ", ";
    extra += "\"speed_limited\": " + std::to_string(n.speed_limited) + ", ";
    extra += "\"rate_dropped\": " + std::to_string(n.rate_dropped) + ", ";
    if (const auto d = command_reader_.delay_stats()) {
      log::info("injected delay on ", dds::kHandCommand.name, ": ", dds::describe(*d));
      extra += "\"delay\": {\"released\": " + std::to_string(d->released) +
               ", \"error_mean_ms\": " + std::to_string(d->error_mean_ms) +
               ", \"error_p99_ms\": " + std::to_string(d->error_p99_ms) +
               ", \"error_max_ms\": " + std::to_string(d->error_max_ms) +
               ", \"realtime\": " + (d->realtime ? "true" : "false") + "}, ";
    }
    extra += "\"first_command_state_ns\": " + std::to_string(first_command_state_ns_) + ", ";
    extra += "\"commands_lost\": " + std::to_string(seq_gaps_.lost()) + ", ";
    stage_times_.write(extra);
  }

 private:
  static hardware::HandHardware& activated(hardware::HandHardware& hw) {
    hw.activate(monotonic_ns());
    return hw;
  }
  const hand::HandProfile& profile() const { return controller_.config().profile; }

  void on_command(const HandCommand& cmd) {
    const std::int64_t received_ns = realtime_ns(), received_mono = monotonic_ns();
    const std::lock_guard lock(mutex_);
    const hand::CommandMode mode = hand::command_mode_of(static_cast<std::uint32_t>(cmd.mode()));
    const hand::CommandResult result = controller_.command(
        {cmd.header().seq(), cmd.header().origin_stamp_ns(), mode, cmd.joints()}, received_mono);
    if (result == hand::CommandResult::kRefused || result == hand::CommandResult::kRefusedMode) {
      if (log_refused_.due(controller_.counters().refused)) log_refusal(cmd, mode, result);
      return;
    }
    seq_gaps_.on_valid(cmd.header().seq());
    if (result == hand::CommandResult::kHeldBackNoState &&
        controller_.counters().held_back_no_state == 1) {
      log::warn("holding commands until the hand reports its joints (the first setpoint steps "
                "from where the hand is)");
    }
    if (result == hand::CommandResult::kSent) {
      // The source whose commands the hand is sent (a refused owner's are not applied).
      applied_source_ = command_reader_.followed().source;
      stage_times_.add(StageTimes::kCommandHop, received_ns - cmd.header().stamp_ns());
      stage_times_.add(StageTimes::kOperatorToServer, received_ns - cmd.header().origin_stamp_ns());
      stage_times_.add(StageTimes::kCommandToFrames, monotonic_ns() - received_mono);
    }
    record_written(monotonic_ns());
  }

  /// The pending command, when the rate limit lets it out. Requires mutex_.
  void poll(std::int64_t now) {
    const std::uint64_t before = controller_.counters().commands_sent;
    controller_.poll(now);
    if (controller_.counters().commands_sent != before) {
      applied_source_ = command_reader_.followed().source;
    }
    record_written(now);
  }

  /// When each setpoint the controller wrote went out, for the hand's turnaround. Requires mutex_.
  void record_written(std::int64_t now) {
    for (; recorded_index_ < controller_.setpoints_written(); ++recorded_index_) {
      sent_mono_ns_[(recorded_index_ + 1) % sent_mono_ns_.size()] = now;
    }
  }

  /// One line: what was refused, what this hand takes, and which hand the command was for.
  /// Requires mutex_.
  void log_refusal(const HandCommand& cmd, hand::CommandMode mode, hand::CommandResult result) {
    const hand::HandProfile& p = profile();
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
              "; the hand holds (", controller_.counters().refused, " refused so far)");
  }

  /// Once when the hardware's health changes: a fault is an error naming its cause, its end a
  /// line saying what it is now. Requires mutex_.
  void log_health(std::int64_t now) {
    const hardware::HealthReport h = hardware_->health(now);
    if (h == logged_health_) return;
    using hardware::Health;
    if (h.health == Health::kFault || h.health == Health::kBusOff) {
      log::error(hardware::health_name(h.health), ": ", h.reason);
    } else if (logged_health_.health == Health::kFault || logged_health_.health == Health::kBusOff) {
      log::info("the hand is ", hardware::health_name(h.health), " again (was ",
                hardware::health_name(logged_health_.health), ": ", logged_health_.reason, ")");
    } else if (h.health == Health::kOk) {
      log::info("the hand is ready: ", hardware_->describe(), "; hand profile '", profile().name,
                "'");
    }
    logged_health_ = h;
  }

  // hardware::HandMeasurementSink: on the loop's thread, from inside hardware_.cycle().
  void on_measurement(const hardware::HandMeasurement& m, std::int64_t now_ns) override {
    const std::lock_guard lock(mutex_);
    measurement_mono_ = now_ns;
    controller_.on_measurement(m, now_ns);
    measurement_mono_ = 0;
  }

  // hand::HandStateSink, called by controller_ under mutex_.
  void publish(const hand::HandStateReport& r) override {
    if (r.from_hand && r.origin_stamp_ns != 0 && measurement_mono_ != 0 && r.setpoint_index != 0) {
      std::int64_t& sent = sent_mono_ns_[r.setpoint_index % sent_mono_ns_.size()];
      if (sent != 0) {
        stage_times_.add(StageTimes::kHandTurnaround, measurement_mono_ - sent);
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
    s.speed_limited(controller_.counters().speed_limited);
    s.rate_dropped(controller_.counters().rate_dropped);
    if (!state_writer_.write(s)) log::warn("hand state write failed");
    if (r.origin_stamp_ns != 0 && first_command_state_ns_ == 0) {
      first_command_state_ns_ = s.header().stamp_ns();  // start-up, for --stats
    }
    if (r.from_hand && measurement_mono_ != 0) {
      stage_times_.add(StageTimes::kFrameToState, monotonic_ns() - measurement_mono_);
    }
  }

  std::string name_;
  std::unique_ptr<hardware::HandHardware> hardware_;  // its own lock: cycle() runs outside mutex_
  // Everything below up to the DDS entities is under mutex_ (DDS thread and main loop).
  std::mutex mutex_;
  hand::HandController controller_;
  hardware::HealthReport logged_health_;
  log::Every log_refused_{100};
  StageTimes stage_times_;
  std::array<std::int64_t, 256> sent_mono_ns_{};  // when each setpoint went out, by index
  std::uint64_t recorded_index_ = 0;               // setpoints whose time is in sent_mono_ns_
  std::int64_t measurement_mono_ = 0;              // of the measurement being handled; 0: none
  hand::CommandSeqGaps seq_gaps_;            // commands missing between two received ones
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
                 "(config/hands/*.yaml, docs/hands.md); its hardware: section chooses the "
                 "backend (can, dynamixel, ros2_control: docs/hardware.md), can without one");
  std::string device;
  cli.add_option("--device", device,
                 "backend dynamixel: the servo chain's serial port, over the profile's "
                 "hardware.dynamixel.device (a /dev/serial/by-id/... path is stable)");
  return app::run(cli, argc, argv, "hand-server", common, [&] {
    HandServerConfig config;
    static_cast<hand::HandServerConfig&>(config) =
        hand::load_hand_server_config(common.config, config::resolve_hand_profile(hand_profile));
    config.hardware = hand_backends::read_hand_hardware(config::hand_profile_file(hand_profile),
                                                        config.controller.profile);
    config.device = device;
    HandServerComponent server(
        config, {common.domain, common.qos, app::instance_name(common, "hand-server")}, stats);
    server.run();
    return app::kExitOk;
  });
}
