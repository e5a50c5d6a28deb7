// teleop-tracker: publishes teleop/wrist (operator wrist pose and dead-man switch). Sources:
// synthetic (a scripted wrist with dead-man presses and releases, teleop::synthetic), at
// rate_hz; replay (a recorded CSV, synthetic/wrist_replay.hpp, or a recorded session's
// wrist.csv, docs/session.md), at the recorded spacing divided by --speed; camera (paper 2's
// coloured wrist band seen by a calibrated camera, teleop::camera, docs/camera-tracker.md), one
// sample per frame of a V4L2 device (--device) or a video file (--video, at its own fps times
// --speed), deadman false while the band is not seen. With --deadman evdev:PATH:KEY a physical
// switch (teleop::deadman, docs/deadman.md) alone decides each sample's deadman, whatever the
// synthetic or replayed source says (with the camera: the switch held and the band seen); it
// is read, without blocking, once per sample. Every sample of every source passes
// wrist::check_wrist_pose before it is published; one that fails is dropped and counted.

#include <memory>
#include <optional>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/camera/band_tracker.hpp"
#include "teleop/camera/camera_config.hpp"
#include "teleop/camera/frame_source.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/deadman/evdev_switch.hpp"
#include "teleop/session/session.hpp"
#include "teleop/synthetic/synthetic_wrist.hpp"
#include "teleop/synthetic/wrist_replay.hpp"
#include "teleop/wrist/wrist_check.hpp"

namespace teleop::tracker {
namespace {

struct TrackerConfig {
  std::string source = "synthetic";
  std::string replay_file;  // source replay: the CSV or session to publish
  double replay_speed = 1.0;  // source replay and a camera's video file: 2 plays twice as fast
  std::string device;       // source camera: a V4L2 camera, its path or index
  std::string video;        // source camera: a video file instead
  std::string origin = "(command line)";  // where device / video came from, for errors
  double rate_hz = 100.0;   // Hz
  double duration_s = 0.0;
  int wait_readers = 0;           // --wait-readers: publish once this many readers matched
  double wait_timeout_s = 10.0;   // ... or after this long, s  // s; 0: until SIGINT/SIGTERM
  std::optional<deadman::Spec> deadman;  // --deadman: the physical switch; none: the source's
  synthetic::SyntheticWristConfig synthetic;
  camera::BandTrackerConfig camera;
};

/// The `deadman` key: "evdev:PATH:KEY", empty for none.
/// @throws ConfigError naming the file, the key and the value.
std::optional<deadman::Spec> parse_deadman(const std::string& file, const std::string& value) {
  if (value.empty()) return std::nullopt;
  try {
    return deadman::parse_spec(value);
  } catch (const Error& e) {
    throw ConfigError(file, std::string("deadman: ") + e.what());
  }
}

TrackerConfig load_config(const std::string& path) {
  TrackerConfig c;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  root.get<std::string>("source", c.source, config::one_of({"synthetic", "replay", "camera"}));
  root.get<std::string>("replay_file", c.replay_file);
  root.get<double>("replay_speed", c.replay_speed, config::in_range(0.01, 100.0));
  root.get<std::string>("device", c.device);
  root.get<std::string>("video", c.video);
  if (!c.device.empty() && !c.video.empty()) {
    root.fail("video", c.video, "either device or video, not both (device is '" + c.device + "')");
  }
  if (!c.device.empty() || !c.video.empty()) c.origin = path;
  config::ConfigNode cam = root.child("camera");
  camera::read_config(cam, c.camera);
  root.get<double>("rate_hz", c.rate_hz, config::in_range(1.0, 5000.0));
  root.get<double>("duration_s", c.duration_s, config::non_negative());
  std::string deadman;
  root.get<std::string>("deadman", deadman);
  c.deadman = parse_deadman(path, deadman);
  config::ConfigNode syn = root.child("synthetic");
  syn.get<double>("radius_m", c.synthetic.radius_m, config::in_range(0.0, 1.0));
  syn.get<double>("period_s", c.synthetic.period_s, config::in_range(0.1, 600.0));
  syn.get<double>("release_every_s", c.synthetic.release_every_s, config::in_range(1.5, 600.0));
  syn.finish();
  root.finish();
  return c;
}

/// A recorded session (its folder or wrist.csv) or the plain wrist CSV; a file cut mid-line
/// is read up to its last whole line, and the cut is logged with its line.
/// @throws teleop::Error / InputError naming the file and line.
std::vector<synthetic::ReplaySample> load_replay(const std::string& path) {
  if (!session::is_session(path)) {
    synthetic::WristCsv csv = synthetic::load_wrist_csv(path);
    if (!csv.cut.empty()) log::warn(csv.cut);
    return std::move(csv.samples);
  }
  std::vector<synthetic::ReplaySample> out;
  for (const session::RecordedWrist& w : session::read_wrist(path)) {
    out.push_back(
        {w.header.stamp_ns, w.header.replay_ns,
         Eigen::Vector3d(w.position[0], w.position[1], w.position[2]),
         Eigen::Quaterniond(w.orientation[0], w.orientation[1], w.orientation[2], w.orientation[3]),
         w.deadman});
  }
  if (out.empty()) throw Error(session::topic_path(path, session::TopicId::kWrist) + ": no wrist sample to replay");
  return out;
}

/// The camera source's frames: the video file opened now (refused here when it cannot be read),
/// a device on the first read. None for the other sources.
/// @throws ConfigError naming the option or key and the file.
std::optional<camera::FrameSource> open_frames(const TrackerConfig& c) {
  if (c.source != "camera") return std::nullopt;
  if (c.video.empty()) return camera::FrameSource::open_device(c.device);
  try {
    return camera::FrameSource::open_file(c.video);
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw ConfigError(c.origin, c.origin == "(command line)" ? "--video" : "video", c.video,
                      std::string("a video file OpenCV can read (") + e.what() + ")");
  }
}

class TrackerComponent {
 public:
  TrackerComponent(const TrackerConfig& config, const dds::ParticipantOptions& dds_options)
      : config_(config),
        replay_(config.source == "replay" ? load_replay(config.replay_file)
                                          : std::vector<synthetic::ReplaySample>{}),
        frames_(open_frames(config)),
        deadman_(config.deadman ? std::make_unique<deadman::EvdevSwitch>(*config.deadman)
                                : nullptr),
        participant_(dds_options),
        writer_(participant_, dds::kWrist),
        name_(dds_options.name) {}
  TrackerComponent(const TrackerComponent&) = delete;
  TrackerComponent& operator=(const TrackerComponent&) = delete;

  void run() {
    if (frames_) {
      if (frames_->is_file()) {
        log::info("publishing ", dds::kWrist.name, " from the camera source: video ",
                  frames_->name(), " at its ", frames_->fps(), " fps times ",
                  config_.replay_speed, ", one sample per frame (QoS: ",
                  participant_.qos_source(), ")");
      } else {
        log::info("publishing ", dds::kWrist.name, " from the camera source: camera ",
                  frames_->name(), ", one sample per frame (QoS: ", participant_.qos_source(),
                  ")");
      }
    } else if (replay_.empty()) {
      log::info("publishing ", dds::kWrist.name, " from the ", config_.source, " source at ",
                config_.rate_hz, " Hz (QoS: ", participant_.qos_source(), ")");
    } else {
      log::info("publishing ", dds::kWrist.name, " from ", config_.replay_file, ": ",
                replay_.size(), " samples over ",
                static_cast<double>(replay_.back().offset_ns) * 1e-9,
                " s (QoS: ", participant_.qos_source(), ")");
    }
    if (deadman_) {
      if (frames_) {
        log::info("dead-man switch: ", deadman::key_name(deadman_->spec().code), " (code ",
                  deadman_->spec().code, ") of ", deadman_->spec().path,
                  " held and the band seen decide every sample's deadman");
      } else {
        log::info("dead-man switch: ", deadman::key_name(deadman_->spec().code), " (code ",
                  deadman_->spec().code, ") of ", deadman_->spec().path,
                  " decides every sample's deadman; the ", config_.source, " source's is ignored");
      }
      deadman_->poll(monotonic_ns());  // a device there at start is open before the first sample
    }
    if (config_.wait_readers > 0) {
      (void)dds::wait_for_readers(writer_, config_.wait_readers,
                                  duration_ns(config_.wait_timeout_s));
    }
    if (frames_) return run_camera();
    if (!replay_.empty()) return run_replay();
    RateTimer timer(config_.rate_hz);
    const std::int64_t start = monotonic_ns();
    const std::int64_t end = duration_ns(config_.duration_s);  // --duration 1e300: clamped
    while (!shutdown_requested()) {
      const std::int64_t elapsed = monotonic_ns() - start;
      if (end > 0 && elapsed >= end) break;
      step(static_cast<double>(elapsed) * 1e-9);
      timer.wait();
    }
    log_end();
  }

 private:
  /// Publishes the file's samples with their recorded spacing (stamped now, as a live
  /// tracker would), then returns; --duration cuts it short. Each is due at its offset_ns
  /// (checked by the reader: never back, within the session's span or at most kMaxGapNs
  /// after the previous line of a plain CSV), so every wait is bounded.
  void run_replay() {
    const std::int64_t start = monotonic_ns();
    const std::int64_t end = duration_ns(config_.duration_s);
    for (const synthetic::ReplaySample& r : replay_) {
      // Clamped: a session's replay time may be as long as its span, and slowed down further.
      const std::int64_t due =
          start + duration_ns(static_cast<double>(r.offset_ns) * 1e-9 / config_.replay_speed);
      if (end > 0 && due - start >= end) break;
      const std::int64_t wait = due - monotonic_ns();
      if (wait > 0 && wait_for_shutdown(wait)) break;
      if (shutdown_requested()) break;
      publish({r.position, r.orientation, r.deadman});
    }
    // The last samples reach the readers before this source goes away.
    (void)writer_.wait_for_acknowledgments(2 * kNsPerS);
    log_end();
  }

  /// One sample per frame, stamped when the frame was captured (a device's buffer stamp) or
  /// read. A file's frames are paced at its fps times --speed and the source ends with the
  /// file; a device's come as the camera delivers them, and while it is away (FrameSource
  /// retries it every 0.5 s) the last pose is published, released, at the last frame rate, so
  /// the arm holds and the stream does not look dead. The band not seen: the last good pose
  /// with deadman false; the relative mapping re-anchors when it is true again.
  void run_camera() {
    camera::BandTracker tracker(config_.camera);
    double fps = frames_->fps();
    if (frames_->is_file() && fps <= 0.0) {
      fps = 30.0;
      log::warn("video ", frames_->name(), " gives no frame rate: played at 30 fps");
    }
    const std::int64_t start = monotonic_ns();
    const std::int64_t end = duration_ns(config_.duration_s);
    camera::TrackResult last;
    std::uint64_t seen = 0, played = 0;
    while (!shutdown_requested()) {
      if (end > 0 && monotonic_ns() - start >= end) break;
      if (frames_->is_file()) {
        const std::int64_t due =
            start + duration_ns(static_cast<double>(played) / (fps * config_.replay_speed));
        const std::int64_t wait = due - monotonic_ns();
        if (wait > 0 && wait_for_shutdown(wait)) break;
      }
      camera::Frame frame;
      const camera::FrameSource::Read r = frames_->read(frame, monotonic_ns());
      if (r == camera::FrameSource::Read::kEnd) break;
      if (r == camera::FrameSource::Read::kAway) {
        publish({last.position, config_.camera.orientation, false}, realtime_ns(), false);
        const double away_fps = frames_->fps() > 0.0 ? frames_->fps() : 30.0;
        if (wait_for_shutdown(duration_ns(1.0 / away_fps))) break;
        continue;
      }
      last = tracker.step(frame.bgr);
      if (last.changed || played == 0) {
        if (last.seen) {
          log::info("band found (frame ", frames_->frames() - 1, ", ", last.detection.width_px,
                    " px wide at ", last.detection.u, ", ", last.detection.v, ")");
        } else {
          log::info("band lost (frame ", frames_->frames() - 1, "): deadman false, holding the "
                    "last pose until it is seen again");
        }
      }
      seen += last.seen;
      ++played;
      publish({last.position, last.orientation, last.seen}, frame.stamp_ns, true);
    }
    // The last samples reach the readers before this source goes away.
    if (frames_->is_file()) (void)writer_.wait_for_acknowledgments(2 * kNsPerS);
    log::info("camera: ", played, " frames, the band seen in ", seen);
    log_end();
    // A video that ends before its first frame decodes is an empty input: refused, exit 1
    // (README, "Empty inputs"), not a run that tracked nothing and looks fine.
    if (frames_->is_file() && played == 0 && !shutdown_requested()) {
      throw Error(frames_->name() + ": no frame of the video could be decoded (nothing published)");
    }
  }

  void log_end() const {
    log::info("published ", seq_, " samples; refused ", refused_,
              " that were no wrist pose (teleop/wrist/wrist_check.hpp)");
    if (deadman_) log::info("dead-man switch ", deadman_->summary());
  }

  void step(double t_s) { publish(synthetic::synthetic_wrist(config_.synthetic, t_s)); }

  /// `gate`: the source's deadman still counts beside the switch (the camera's: band seen).
  /// A sample that is no wrist pose (wrist::check_wrist_pose, the check every source makes)
  /// is dropped and counted, and logged at most once a second.
  void publish(const synthetic::WristSample& w, std::int64_t stamp_ns = 0, bool gate = false) {
    const std::string problem = wrist::check_wrist_pose(
        {w.position.x(), w.position.y(), w.position.z()},
        {w.orientation.w(), w.orientation.x(), w.orientation.y(), w.orientation.z()});
    if (!problem.empty()) {
      ++refused_;
      const std::int64_t mono = monotonic_ns();
      if (last_refusal_log_ns_ == 0 || mono - last_refusal_log_ns_ >= kNsPerS) {
        log::warn("wrist sample not published, ", problem, " (", refused_, " refused so far)");
        last_refusal_log_ns_ = mono;
      }
      return;
    }
    bool engaged = w.deadman;
    if (deadman_) {
      // Read here, once per sample and never blocking: the switch's state is what this
      // sample carries, and a release since the previous sample is never skipped.
      deadman_->poll(monotonic_ns());
      engaged = deadman_->take() && (!gate || w.deadman);
    }
    WristPose s;
    const std::int64_t now = stamp_ns != 0 ? stamp_ns : realtime_ns();
    s.header().seq(seq_++);
    s.header().stamp_ns(now);
    s.header().origin_stamp_ns(now);
    s.header().source(name_);
    s.pose().position().x(w.position.x());
    s.pose().position().y(w.position.y());
    s.pose().position().z(w.position.z());
    s.pose().orientation().w(w.orientation.w());
    s.pose().orientation().x(w.orientation.x());
    s.pose().orientation().y(w.orientation.y());
    s.pose().orientation().z(w.orientation.z());
    s.deadman(engaged);
    if (!writer_.write(s)) log::warn("write failed for sample ", seq_ - 1);
  }

  TrackerConfig config_;
  std::vector<synthetic::ReplaySample> replay_;  // empty: the synthetic source
  std::optional<camera::FrameSource> frames_;    // the camera source's; none: another source
  std::unique_ptr<deadman::EvdevSwitch> deadman_;  // --deadman; null: the source's deadman
  dds::Participant participant_;
  dds::Writer<WristPosePubSubType> writer_;
  std::string name_;
  std::uint64_t seq_ = 0;
  std::uint64_t refused_ = 0;  // samples that were no wrist pose: never published
  std::int64_t last_refusal_log_ns_ = 0;
};

}  // namespace
}  // namespace teleop::tracker

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::tracker;
  CLI::App cli{"teleop-tracker: publishes the operator's wrist pose on teleop/wrist"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::optional<std::string> source;
  std::optional<double> rate;
  std::optional<double> duration;
  std::optional<std::string> replay;
  cli.add_option("--source", source,
                 "wrist source: synthetic (scripted, with dead-man presses), replay (--replay "
                 "FILE), camera (a coloured wrist band: --device or --video; "
                 "docs/camera-tracker.md)")
      ->check(CLI::IsMember({"synthetic", "replay", "camera"}));
  cli.add_option("--replay", replay,
                 "CSV to replay (stamp_ns,x,y,z,qw,qx,qy,qz,deadman), or a recorded session (its "
                 "folder or wrist.csv); implies --source replay");
  std::optional<std::string> device;
  std::optional<std::string> video;
  cli.add_option("--device", device,
                 "camera: a V4L2 camera, /dev/videoN or its index N (retried every 0.5 s while "
                 "it delivers no frames); implies --source camera")
      ->type_name("DEVICE");
  cli.add_option("--video", video,
                 "camera: a video file to track instead of a camera, played at its own fps "
                 "(times --speed); the source ends with the file; implies --source camera")
      ->type_name("FILE");
  std::optional<double> speed;
  cli.add_option("--speed", speed, "replay and --video: speed factor (2: twice as fast)")
      ->check(CLI::Range(0.01, 100.0));
  cli.add_option("--rate", rate, "publishing rate in Hz")->check(CLI::Range(1.0, 5000.0));
  cli.add_option("--duration", duration, "stop after S seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  int wait_readers = 0;
  double wait_timeout = 10.0;
  cli.add_option("--wait-readers", wait_readers,
                 "start publishing once N readers matched (or --wait-timeout passed)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--wait-timeout", wait_timeout, "longest wait for --wait-readers, s")
      ->check(CLI::NonNegativeNumber);
  std::optional<std::string> deadman_switch;
  cli.add_option("--deadman", deadman_switch,
                 "a physical dead-man switch: a key of a Linux input device (a foot pedal, a "
                 "keyboard key, a gamepad button), e.g. evdev:/dev/input/by-id/...-event-kbd:"
                 "KEY_SPACE; held = engaged, released or the device gone = disengaged. It alone "
                 "decides WristPose.deadman, whatever the synthetic or replayed source says "
                 "(docs/deadman.md)")
      ->type_name("evdev:PATH:KEY")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            try {
              (void)deadman::parse_spec(value);
              return {};
            } catch (const Error& e) {
              return e.what();
            }
          },
          ""));
  return app::run(cli, argc, argv, "tracker", common, [&] {
    TrackerConfig config = load_config(common.config);
    if (source) config.source = *source;
    if (replay) {
      config.replay_file = *replay;
      if (!source) config.source = "replay";
    }
    if (config.source == "replay" && config.replay_file.empty()) {
      throw ConfigError(common.config.empty() ? "(command line)" : common.config, "replay_file",
                        "nothing", "a CSV file for the replay source (--replay FILE)");
    }
    if (device && video) {
      throw ConfigError("(command line)", "--video", *video,
                        "either --device or --video, not both (--device is '" + *device + "')");
    }
    if (device || video) {
      config.device = device.value_or("");
      config.video = video.value_or("");
      config.origin = "(command line)";
      if (!source) config.source = "camera";
    }
    if (config.source == "camera" && config.device.empty() && config.video.empty()) {
      throw ConfigError(common.config.empty() ? "(command line)" : common.config,
                        common.config.empty() ? "--device" : "device", "nothing",
                        "a camera (--device /dev/videoN) or a video file (--video FILE) for the "
                        "camera source");
    }
    if (rate && config.source == "camera") {
      throw ConfigError("(command line)", "--rate", std::to_string(*rate) + " with --source camera",
                        "no --rate: one sample a frame, at the camera's or the video's frame rate");
    }
    if (rate) config.rate_hz = *rate;
    if (speed) config.replay_speed = *speed;
    if (duration) config.duration_s = *duration;
    if (deadman_switch) config.deadman = deadman::parse_spec(*deadman_switch);
    config.wait_readers = wait_readers;
    config.wait_timeout_s = wait_timeout;
    TrackerComponent tracker(config, {common.domain, common.qos,
                                      app::instance_name(common, "tracker")});
    tracker.run();
    return app::kExitOk;
  });
}
