// teleop-glove: publishes teleop/glove from a glove source.
// Sources: synthetic (a scripted operator, teleop::synthetic, at a fixed rate; its script is
// paper 1's CyberGlove operator with its tasks or the calibration protocol, or paper 2's
// gesture operator with 20 joint angles, in turn or following teleop-collect's prompts on
// teleop/collect/prompt with --script collect), replay (a recorded session's glove
// samples with their original timing, or --speed times faster), cyberglove (a CyberGlove on
// a serial port, docs/cyberglove.md) and udp (glove datagrams from a vendor SDK's sender,
// docs/glove-udp.md). A real device that stops (unplugged, silent, garbled) publishes
// nothing until it is back: the mapper's deadline then holds the hand in its safe pose.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "teleop/app/app.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gloves/cyberglove_driver.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/gloves/rate_cap.hpp"
#include "teleop/gloves/udp_glove.hpp"
#include "teleop/session/session.hpp"
#include "teleop/synthetic/synthetic_calibration.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"
#include "teleop/synthetic/synthetic_glove.hpp"

namespace teleop::glove {
namespace {

/// --source cyberglove: the serial glove.
struct CyberGloveConfig {
  gloves::CyberGloveOptions driver;
  double silence_s = 0.5;  // no record for this long: reported, and the glove reconnected
};

/// The serial glove's records are capped at this many times its rate: a USB serial adapter
/// hands records over in bursts of two or three, which must not be thinned, while a stream
/// faster than the glove was set to is still cut down (docs/cyberglove.md, "Rate").
constexpr double kCyberGloveCapFactor = 1.5;

/// --source udp: glove datagrams.
struct UdpConfig {
  std::string bind = "127.0.0.1";  // 0.0.0.0: senders on other machines too
  int port = 9870;
  double silence_s = 1.0;  // no datagram for this long: reported
  /// The most samples published a second, Hz: a faster sender's datagrams are thinned to this
  /// rate, the latest one winning (docs/glove-udp.md, "Rate").
  double rate_hz = 200.0;
};

struct GloveConfig {
  std::string source = "synthetic";  // synthetic | replay | cyberglove | udp
  double rate_hz = 100.0;            // synthetic: publishing rate, Hz
  double duration_s = 0.0;           // stop after this long, s; 0: until SIGINT/SIGTERM
  int wait_readers = 0;              // --wait-readers: publish once this many readers matched
  double wait_timeout_s = 10.0;      // ... or after this long, s
  std::string script = "tasks";      // synthetic: tasks (paper 1) | calibration (protocol) |
                                     // collect (gesture operator: teleop-collect's prompts)
  synthetic::SyntheticGloveConfig synthetic;
  synthetic::SyntheticCalibrationConfig calibration;  // script calibration: the user's sensors
  std::string replay_path;           // replay: a session folder or its glove.csv
  double replay_speed = 1.0;         // replay: 2 plays twice as fast
  /// Which synthetic operator: cyberglove (paper 1: 22 raw counts, free motion and nine
  /// grasps) or gesture (paper 2: 20 joint angles, the three gestures in turn).
  std::string op = "cyberglove";
  synthetic::GestureScriptConfig gesture;
  CyberGloveConfig cyberglove;
  UdpConfig udp;
};

GloveConfig load_config(const std::string& path) {
  GloveConfig c;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  root.get<std::string>("source", c.source,
                        config::one_of({"synthetic", "replay", "cyberglove", "udp"}));
  root.get<double>("rate_hz", c.rate_hz, config::in_range(1.0, 5000.0));
  root.get<double>("duration_s", c.duration_s, config::non_negative());
  config::ConfigNode syn = root.child("synthetic");
  syn.get<std::string>("script", c.script, config::one_of({"tasks", "calibration", "collect"}));
  int calibration_seed = static_cast<int>(c.calibration.seed);
  syn.get<int>("calibration_seed", calibration_seed, config::int_in_range(0, 1 << 30));
  c.calibration.seed = static_cast<std::uint64_t>(calibration_seed);
  int seed = static_cast<int>(c.synthetic.seed);
  syn.get<int>("seed", seed, config::int_in_range(0, 1 << 30));
  c.synthetic.seed = static_cast<std::uint64_t>(seed);
  syn.get<double>("period_s", c.synthetic.period_s, config::in_range(0.1, 600.0));
  syn.get<double>("noise_counts", c.synthetic.noise_counts, config::in_range(0.0, 50.0));
  c.calibration.noise_counts = c.synthetic.noise_counts;
  syn.get<double>("hand_size", c.synthetic.hand_size, config::in_range(0.85, 1.15));
  syn.get<double>("free_motion_s", c.synthetic.free_motion_s, config::in_range(0.0, 600.0));
  syn.get<double>("grasp_s", c.synthetic.grasp_s, config::in_range(0.5, 600.0));
  syn.get<bool>("grasps", c.synthetic.grasps);
  syn.finish();
  config::ConfigNode replay = root.child("replay");
  replay.get<std::string>("path", c.replay_path);
  replay.get<double>("speed", c.replay_speed, config::in_range(0.01, 100.0));
  replay.finish();
  root.get<std::string>("operator", c.op, config::one_of({"cyberglove", "gesture"}));
  config::ConfigNode g = root.child("gesture_operator");
  int gseed = static_cast<int>(c.gesture.op.seed);
  g.get<int>("seed", gseed, config::int_in_range(0, 1 << 30));
  c.gesture.op.seed = static_cast<std::uint64_t>(gseed);
  g.get<double>("hand_length_cm", c.gesture.op.hand.length_cm, config::in_range(12.0, 28.0));
  g.get<double>("hand_width_cm", c.gesture.op.hand.width_cm, config::in_range(6.0, 16.0));
  g.get<double>("noise_rad", c.gesture.op.noise_rad, config::in_range(0.0, 0.5));
  g.get<double>("style_rad", c.gesture.op.style_rad, config::in_range(0.0, 0.5));
  g.get<double>("close_s", c.gesture.close_s, config::in_range(0.1, 600.0));
  g.get<double>("hold_s", c.gesture.hold_s, config::in_range(0.0, 600.0));
  g.get<double>("open_s", c.gesture.open_s, config::in_range(0.1, 600.0));
  g.get<double>("rest_s", c.gesture.rest_s, config::in_range(0.0, 600.0));
  g.finish();
  config::ConfigNode cg = root.child("cyberglove");
  cg.get<std::string>("device", c.cyberglove.driver.device);
  cg.get<int>("baud", c.cyberglove.driver.baud,
              [](const int& b) {
                return gloves::supported_baud(b)
                           ? std::string{}
                           : std::string("one of 9600, 19200, 38400, 57600, 115200, 230400");
              });
  std::string mode = c.cyberglove.driver.stream ? "stream" : "poll";
  cg.get<std::string>("mode", mode, config::one_of({"stream", "poll"}));
  c.cyberglove.driver.stream = mode == "stream";
  cg.get<double>("rate_hz", c.cyberglove.driver.rate_hz, config::in_range(1.0, 150.0));
  cg.get<double>("silence_s", c.cyberglove.silence_s, config::in_range(0.05, 60.0));
  if (cg.has("channel_map")) {
    gloves::ChannelMap map{};
    cg.get_array<int, gloves::kProjectChannels>("channel_map", map, config::int_in_range(-1, 21));
    c.cyberglove.driver.channel_map = map;
  }
  cg.finish();
  config::ConfigNode udp = root.child("udp");
  udp.get<std::string>("bind", c.udp.bind, [](const std::string& a) {
    return gloves::is_ipv4_address(a) ? std::string{} : std::string("an IPv4 address (127.0.0.1, 0.0.0.0)");
  });
  udp.get<int>("port", c.udp.port, config::int_in_range(1, 65535));
  udp.get<double>("silence_s", c.udp.silence_s, config::in_range(0.05, 60.0));
  udp.get<double>("rate_hz", c.udp.rate_hz, config::in_range(1.0, 1000.0));
  udp.finish();
  root.finish();
  return c;
}

/// The IDL's glove model of a teleop::gloves glove kind (the same numbers, session.cpp checks).
GloveModel idl_model(gloves::GloveKind kind) { return static_cast<GloveModel>(kind); }

/// Publishes glove samples: the synthetic operator at a fixed rate, or a recorded session.
class GloveComponent {
 public:
  GloveComponent(const GloveConfig& config, const dds::ParticipantOptions& dds_options)
      : config_(config),
        replay_(config.source == "replay" ? session::read_glove(config.replay_path)
                                          : std::vector<session::RecordedGlove>{}),
        participant_(dds_options),
        writer_(participant_, dds::kGlove),
        tasks_(config.synthetic),
        calibration_(config.calibration),
        gesture_(config.gesture),
        collect_(config.gesture.op),
        name_(dds_options.name) {
    if (config.source == "synthetic" && config.script == "collect") {
      if (config.op != "gesture") {
        throw ConfigError("command line", "--script", "collect",
                          "tasks or calibration for the cyberglove operator (collect is the "
                          "gesture operator's: --operator gesture)");
      }
      prompts_.emplace(participant_, dds::kCollectPrompt,
                       [this](const CollectPrompt& p, const dds::SampleMeta&) { on_prompt(p); });
    }
    if (config.source == "replay" && replay_.empty()) {
      throw Error(session::topic_path(config.replay_path, session::TopicId::kGlove) +
                  ": no glove sample to replay");
    }
  }
  GloveComponent(const GloveComponent&) = delete;
  GloveComponent& operator=(const GloveComponent&) = delete;

  void run() {
    if (config_.source == "cyberglove") return run_cyberglove();
    if (config_.source == "udp") return run_udp();
    const bool replay = config_.source == "replay";
    const std::string what =
        replay ? "replay of " + session::topic_path(config_.replay_path, session::TopicId::kGlove) +
                     " (" + std::to_string(replay_.size()) + " samples, speed " +
                     std::to_string(config_.replay_speed) + ")"
               : "synthetic source (" + config_.op + " operator" +
                     (config_.op == "cyberglove" || prompts_ ? ", " + config_.script + " script" : "") +
                     ") at " +
                     std::to_string(config_.rate_hz) + " Hz";
    log::info("publishing ", dds::kGlove.name, " from the ", what,
              config_.duration_s > 0 ? " for " + std::to_string(config_.duration_s) + " s" : "",
              " (QoS: ", participant_.qos_source(), ")");
    if (config_.wait_readers > 0) {
      (void)dds::wait_for_readers(writer_, config_.wait_readers,
                                  duration_ns(config_.wait_timeout_s));
    }
    if (replay) {
      run_replay();
    } else {
      run_synthetic();
    }
    log::info("published ", seq_, " samples (", skipped_, " ticks overran), refused ", refused_,
              " out of their glove model's range; ", writer_.matched(),
              " readers matched at the end");
  }

 private:
  void run_synthetic() {
    RateTimer timer(config_.rate_hz);
    const std::int64_t start = monotonic_ns();
    const std::int64_t end = duration_ns(config_.duration_s);  // --duration 1e300: clamped
    while (!shutdown_requested()) {
      const std::int64_t elapsed = monotonic_ns() - start;
      if (end > 0 && elapsed >= end) break;
      const double t_s = static_cast<double>(elapsed) * 1e-9;
      if (prompts_) {
        synthetic::GloveAngles angles;
        int performed = 0;
        {
          const std::lock_guard lock(collect_mutex_);
          if (cue_) collect_.on_cue(*cue_, t_s);
          angles = collect_.sample(t_s);
          performed = collect_.performed();
        }
        publish(GLOVE_JOINT_ANGLES20, std::vector<double>(angles.begin(), angles.end()),
                performed);
        // The collector is done: a little more of the open hand, then this source ends.
        if (collect_done_ns_ > 0 && monotonic_ns() - collect_done_ns_ > 500 * kNsPerMs) {
          log::info("teleop-collect says the protocol is done: stopping");
          break;
        }
      } else if (config_.op == "gesture") {
        const synthetic::GestureScriptSample g = gesture_.sample(t_s);
        // performed: the gesture id the scripted operator performs (0 at rest, 1..3).
        publish(GLOVE_JOINT_ANGLES20, std::vector<double>(g.angles.begin(), g.angles.end()),
                g.performed);
      } else if (config_.script == "calibration") {
        publish(GLOVE_CYBERGLOVE_RAW22, calibration_.sample(t_s), 0);
      } else {
        synthetic::SyntheticGloveSample sample = tasks_.labelled_sample(t_s);
        // performed: the GT the scripted operator performs (0 free motion, 1..9 grasps).
        publish(GLOVE_CYBERGLOVE_RAW22, std::move(sample.raw), sample.performed);
      }
      skipped_ += static_cast<std::uint64_t>(timer.wait());
    }
  }

  /// Each recorded sample is due at its replay time (its stamp's offset from its source's
  /// first stamp, session.hpp) divided by the speed; a long pause in the recording is waited
  /// out interruptibly. The reader checked every stamp against the manifest's span and
  /// replay times never go back, so no wait is longer than the session.
  void run_replay() {
    const std::int64_t start = monotonic_ns();
    const std::int64_t end = duration_ns(config_.duration_s);
    for (session::RecordedGlove& g : replay_) {
      // Clamped: a replay time may be as long as the session's span, and slowed down further.
      const std::int64_t offset =
          duration_ns(static_cast<double>(g.header.replay_ns) * 1e-9 / config_.replay_speed);
      if (end > 0 && offset >= end) break;
      const std::int64_t due = start + std::max<std::int64_t>(offset, 0);
      const std::int64_t wait = due - monotonic_ns();
      if (wait > 20 * kNsPerMs && wait_for_shutdown(wait - 10 * kNsPerMs)) return;
      if (shutdown_requested()) return;
      sleep_until_monotonic(due);
      if (monotonic_ns() - due > 5 * kNsPerMs) ++skipped_;
      publish(g.model, std::move(g.values), g.performed, 0, g.header.line);
    }
    // The last samples reach the readers before this source goes away.
    (void)writer_.wait_for_acknowledgments(2 * kNsPerS);
  }

  bool out_of_time(std::int64_t start) const {
    const std::int64_t end = duration_ns(config_.duration_s);
    return end > 0 && monotonic_ns() - start >= end;
  }

  /// A CyberGlove on a serial port. Each whole, checked record is published as it arrives
  /// (stream mode) or as the poll loop asks for it; anything else publishes nothing: a
  /// device that is absent or went away is retried every 0.5 s, a glove that falls silent
  /// for silence_s is reported and reconnected, a glove out of its interface unit is
  /// reported until it is back. Each condition is logged once when it starts and once when
  /// it ends, never per frame.
  void run_cyberglove() {
    const CyberGloveConfig& c = config_.cyberglove;
    gloves::CyberGloveDriver driver(c.driver);
    const std::int64_t start = monotonic_ns();
    const std::int64_t silence_ns = duration_ns(c.silence_s);
    std::optional<RateTimer> poll_timer;
    if (!c.driver.stream) poll_timer.emplace(c.driver.rate_hz);
    const double cap_hz = c.driver.rate_hz * kCyberGloveCapFactor;
    gloves::RateCap cap(cap_hz, gloves::RateCap::burst_for(cap_hz));
    std::vector<double> held;  // a record the cap holds back, published when due
    std::string connect_problem;  // the last connect failure logged
    std::int64_t last_record = start;
    bool silent = false, out = false;
    std::uint64_t connects = 0, timeouts = 0;
    int line_warned_sensors = 0;  // the sensor count the line's capacity was warned for
    std::vector<double> channels;
    log::info("publishing ", dds::kGlove.name, " from the CyberGlove on ", c.driver.device, " (",
              c.driver.baud, " baud, ",
              c.driver.stream ? "streaming" : "polled", " at ", c.driver.rate_hz, " Hz",
              config_.duration_s > 0 ? ", for " + std::to_string(config_.duration_s) + " s" : "",
              "; QoS: ", participant_.qos_source(), ")");
    while (!shutdown_requested() && !out_of_time(start)) {
      if (!driver.connected()) {
        try {
          const gloves::CyberGloveInfo info = driver.connect();
          ++connects;
          log::info(connects == 1 ? "connected" : "reconnected", " to the CyberGlove on ",
                    c.driver.device, ": ", info.sensors, " sensors, ",
                    info.right_hand ? "right" : "left", " hand, ",
                    c.driver.stream ? "streaming at " + std::to_string(info.stream_rate_hz) + " Hz"
                                    : std::string("polled"),
                    driver.model() == gloves::GloveKind::kCyberGloveRaw18
                        ? "; no DIP sensors: published as cyberglove_raw18 (18 values, "
                          "docs/cyberglove.md)"
                        : std::string());
          const double line_hz = gloves::line_record_rate_hz(c.driver.baud, info.sensors);
          if (c.driver.rate_hz > line_hz && info.sensors != line_warned_sensors) {
            log::warn("a rate of ", c.driver.rate_hz, " Hz is more than the line carries: at ",
                      c.driver.baud, " baud a record of ", info.sensors, " sensors (",
                      gloves::record_bytes(info.sensors), " bytes of 10 bits) comes at most ",
                      line_hz, " times a second, so records come slower than asked (a higher "
                      "baud rate, or a rate of at most ", line_hz, " Hz)");
            line_warned_sensors = info.sensors;
          }
          connect_problem.clear();
          last_record = monotonic_ns();
          silent = false;
        } catch (const ResourceError& e) {
          if (e.what() != connect_problem) {
            log::warn(e.what(), "; publishing nothing, retrying every 0.5 s");
            connect_problem = e.what();
          }
          if (wait_for_shutdown(500 * kNsPerMs)) break;
          continue;
        }
      }
      int timeout_ms = 100;
      if (const std::optional<std::int64_t> due = cap.due_ns()) {
        timeout_ms = static_cast<int>(
            std::clamp<std::int64_t>((*due - monotonic_ns() + kNsPerMs - 1) / kNsPerMs, 0, 100));
      }
      const gloves::CyberGloveDriver::Read r = driver.read(channels, timeout_ms);
      const std::int64_t now = monotonic_ns();
      if (!held.empty() && cap.take_due(now)) {
        publish(idl_model(driver.model()), std::move(held), -1);
        held = {};
      }
      using Read = gloves::CyberGloveDriver::Read;
      if (r == Read::kRecord) {
        if (silent || out) log::info("the CyberGlove sends records again: publishing");
        silent = out = false;
        last_record = now;
        if (cap.offer(now) == gloves::RateCap::Offer::kPublish) {
          held = {};  // none is held when one is published at once: the cap took it first
          publish(idl_model(driver.model()), std::move(channels), -1);
        } else {
          held = std::move(channels);
        }
        channels = {};
        if (poll_timer) skipped_ += static_cast<std::uint64_t>(poll_timer->wait());
      } else if (r == Read::kGloveOut) {
        if (!out) log::warn("the CyberGlove says it is not plugged into its interface unit: publishing nothing until it is");
        out = true;
        last_record = now;  // the unit answers: not silent
        if (poll_timer) skipped_ += static_cast<std::uint64_t>(poll_timer->wait());
      } else if (r == Read::kTimeout) {
        if (timeout_ms == 100) ++timeouts;  // not when woken early for a held record
        if (now - last_record >= silence_ns) {
          if (!silent) {
            log::warn("no record from the CyberGlove for ", c.silence_s,
                      " s: publishing nothing; reconnecting");
          }
          silent = true;
          driver.close();
        }
      } else {
        log::warn(c.driver.device, ": the device went away (", driver.gone_reason(),
                  "): publishing nothing, retrying every 0.5 s");
        connect_problem = "gone";
        driver.close();
      }
    }
    const gloves::CyberGloveCounters& n = driver.counters();
    log::info("published ", seq_, " samples from ", n.records, " records; ", n.garbled,
              " garbled frames and ", n.overlong, " runs of line noise dropped, ", n.glove_out,
              " records with the glove out of its unit, ", n.sample_errors, " sample errors, ",
              timeouts, " read timeouts, ", connects, " connections; ", cap.superseded(),
              " superseded by a newer record (capped at ", c.driver.rate_hz * kCyberGloveCapFactor,
              " Hz), ", refused_, " refused out of their glove model's range; ", writer_.matched(),
              " readers matched at the end");
    (void)writer_.wait_for_acknowledgments(2 * kNsPerS);
  }

  /// Glove datagrams on UDP (docs/glove-udp.md). What is published, dropped, counted and
  /// logged is gloves::DatagramReceiver's; this loop owns the socket, the clock and the cap.
  void run_udp() {
    const UdpConfig& c = config_.udp;
    gloves::UdpGloveSocket socket(c.bind, c.port);
    gloves::DatagramReceiver receiver(duration_ns(c.silence_s));
    const std::int64_t start = monotonic_ns();
    gloves::RateCap cap(c.rate_hz, gloves::RateCap::burst_for(c.rate_hz));
    struct Held {
      GloveModel model = GLOVE_JOINT_ANGLES20;
      std::vector<double> values;
      std::int64_t origin_ns = 0;
    };
    std::optional<Held> held;  // the latest datagram the cap holds back
    log::info("publishing ", dds::kGlove.name, " from glove datagrams on udp ", c.bind, ":",
              socket.port(), ", at most ", c.rate_hz, " samples a second",
              config_.duration_s > 0 ? " for " + std::to_string(config_.duration_s) + " s" : "",
              " (QoS: ", participant_.qos_source(), ")");
    while (!shutdown_requested() && !out_of_time(start)) {
      int timeout_ms = 100;
      if (const std::optional<std::int64_t> due = cap.due_ns()) {
        timeout_ms = static_cast<int>(
            std::clamp<std::int64_t>((*due - monotonic_ns() + kNsPerMs - 1) / kNsPerMs, 0, 100));
      }
      const std::optional<gloves::UdpGloveSocket::Received> r = socket.receive(timeout_ms);
      const std::int64_t now = monotonic_ns();
      if (held && cap.take_due(now)) {
        publish(held->model, std::move(held->values), -1, held->origin_ns);
        held.reset();
      }
      if (!r) {
        if (const std::optional<std::string> line = receiver.quiet(now)) log::warn(*line);
        continue;
      }
      gloves::DatagramReceiver::Outcome o =
          receiver.offer(r->bytes, r->from, r->truncated, now, realtime_ns());
      if (!o.kind) {
        if (o.log_drop) log::warn("glove datagram dropped: ", o.why);
        continue;
      }
      if (!o.note.empty()) log::info(o.note);
      const GloveModel model = idl_model(*o.kind);
      if (cap.offer(now) == gloves::RateCap::Offer::kPublish) {
        held.reset();  // none is held when one is published at once: the cap took it first
        publish(model, std::move(o.values), -1, o.origin_ns);
      } else {
        held = Held{model, std::move(o.values), o.origin_ns};
      }
    }
    // A datagram still held at the end was superseded by the end of the run.
    const std::uint64_t superseded = cap.superseded() + (held ? 1 : 0);
    const gloves::DatagramReceiver::Counters& n = receiver.counters();
    log::info("published ", seq_, " samples from ", n.received, " datagrams; dropped ",
              n.malformed, " malformed, ", n.out_of_order, " out of order, ", n.other_sender,
              " from another sender, ", n.clock_off, " with another clock's stamp, ", superseded,
              " superseded by a newer one (at most ", c.rate_hz, " a second); ",
              writer_.matched(), " readers matched at the end");
    (void)writer_.wait_for_acknowledgments(2 * kNsPerS);
  }

  /// A prompt from teleop-collect (the reader's thread): taken at the next sample.
  void on_prompt(const CollectPrompt& p) {
    synthetic::CollectCue cue;
    cue.step = p.step();
    cue.kind = static_cast<synthetic::CollectCue::Kind>(
        std::clamp<int>(static_cast<int>(p.kind()), 0, 2));
    cue.phase = static_cast<synthetic::CollectCue::Phase>(
        std::clamp<int>(static_cast<int>(p.phase()), 0, 6));
    cue.gesture = std::clamp<int>(p.gesture(), 1, 3);
    cue.level = std::isfinite(p.level()) ? std::clamp(p.level(), 0.0, 1.0) : 0.0;
    cue.phase_s = std::isfinite(p.phase_s()) ? std::clamp(p.phase_s(), 0.0, 600.0) : 0.0;
    cue.phase_elapsed_s =
        std::isfinite(p.phase_elapsed_s()) ? std::clamp(p.phase_elapsed_s(), 0.0, 600.0) : 0.0;
    for (std::size_t i = 0; i < cue.motors.size() && i < p.motors().size(); ++i) {
      cue.motors[i] = std::isfinite(p.motors()[i]) ? std::clamp(p.motors()[i], 0.0, 1.0) : 0.0;
    }
    if (cue.phase == synthetic::CollectCue::Phase::kDone && collect_done_ns_ == 0) {
      collect_done_ns_ = monotonic_ns();
    }
    const std::lock_guard lock(collect_mutex_);
    cue_ = cue;
  }

  /// Publishes one sample, when its values are a sample of its model: the one check every
  /// source makes (gloves::check_glove_values). A refused sample is dropped and counted, and
  /// logged at most once a second. origin_ns: when the sample was taken, if not now (a glove
  /// SDK's own stamp); line: the replayed file's line, 0 for a live source.
  void publish(GloveModel model, std::vector<double> values, int performed,
               std::int64_t origin_ns = 0, std::size_t line = 0) {
    const std::string problem =
        gloves::check_glove_values(static_cast<gloves::GloveKind>(model), values);
    if (!problem.empty()) {
      ++refused_;
      const std::int64_t mono = monotonic_ns();
      if (last_refusal_log_ns_ == 0 || mono - last_refusal_log_ns_ >= kNsPerS) {
        log::warn("glove sample not published, ",
                  line > 0 ? session::topic_path(config_.replay_path, session::TopicId::kGlove) +
                                 ":" + std::to_string(line) + ": "
                           : std::string(),
                  problem, " (", refused_, " refused so far)");
        last_refusal_log_ns_ = mono;
      }
      return;
    }
    GloveSample s;
    const std::int64_t now = realtime_ns();
    s.header().seq(seq_++);
    s.header().stamp_ns(now);
    s.header().origin_stamp_ns(origin_ns != 0 ? origin_ns : now);
    s.header().source(name_);
    s.model(model);
    s.values(std::move(values));
    s.performed(performed);
    if (!writer_.write(s)) log::warn("write failed for sample ", seq_ - 1);
  }

  GloveConfig config_;
  std::vector<session::RecordedGlove> replay_;
  dds::Participant participant_;
  dds::Writer<GloveSamplePubSubType> writer_;
  synthetic::SyntheticGlove tasks_;
  synthetic::SyntheticCalibration calibration_;
  synthetic::GestureScript gesture_;
  synthetic::CollectScript collect_;
  std::mutex collect_mutex_;  // guards cue_ (the prompt reader writes it) and collect_
  std::optional<synthetic::CollectCue> cue_;
  std::atomic<std::int64_t> collect_done_ns_{0};
  std::optional<dds::Reader<CollectPromptPubSubType>> prompts_;  // --script collect
  std::string name_;
  std::uint64_t seq_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t refused_ = 0;  // samples out of their glove model's range: never published
  std::int64_t last_refusal_log_ns_ = 0;
};

}  // namespace
}  // namespace teleop::glove

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::glove;
  CLI::App cli{"teleop-glove: publishes glove samples on teleop/glove"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::vector<std::string> source;
  std::optional<std::string> script;
  std::optional<double> rate;
  std::optional<double> duration;
  std::optional<double> speed;
  cli.add_option("--source", source,
                 "glove source: synthetic, replay SESSION (a recorded session folder or its "
                 "glove.csv), cyberglove (a CyberGlove on --device) or udp (glove datagrams on "
                 "--port, docs/glove-udp.md); default from config")
      ->expected(1, 2);
  std::optional<std::string> device;
  std::optional<int> baud;
  std::optional<std::string> mode;
  cli.add_option("--device", device,
                 "cyberglove: the serial port (/dev/ttyUSB0; implies --source cyberglove)");
  cli.add_option("--baud", baud, "cyberglove: the glove's baud rate (default 115200)")
      ->check(CLI::IsMember({9600, 19200, 38400, 57600, 115200, 230400}));
  cli.add_option("--mode", mode,
                 "cyberglove: stream (the glove sends at --rate, default) or poll (one request a "
                 "sample at --rate)")
      ->check(CLI::IsMember({"stream", "poll"}));
  std::optional<int> port;
  std::optional<std::string> bind;
  cli.add_option("--port", port, "udp: the UDP port to listen on (implies --source udp)")
      ->check(CLI::Range(1, 65535));
  cli.add_option("--bind", bind,
                 "udp: the address to listen on (default 127.0.0.1; 0.0.0.0 lets a sender on "
                 "another machine drive the hand)");
  cli.add_option("--script", script,
                 "synthetic: tasks (free motion and paper 1's grasps), calibration (the "
                 "teleop-calibrate protocol), or collect (with --operator gesture: follows "
                 "teleop-collect's prompts on teleop/collect/prompt, ends when it is done)")
      ->check(CLI::IsMember({"tasks", "calibration", "collect"}));
  cli.add_option("--speed", speed, "replay: speed factor (2: twice as fast)")
      ->check(CLI::Range(0.01, 100.0));
  std::optional<std::string> op;
  cli.add_option("--operator", op,
                 "synthetic operator: cyberglove (paper 1: 22 raw counts, free motion and nine "
                 "grasps) or gesture (paper 2: 20 joint angles, power, semi-power and precision "
                 "in turn); default from config (cyberglove)")
      ->check(CLI::IsMember({"cyberglove", "gesture"}));
  cli.add_option("--rate", rate,
                 "publishing rate in Hz (udp: the most published a second, default 200; a "
                 "faster sender's datagrams are thinned, the latest winning)")->check(CLI::Range(1.0, 5000.0));
  cli.add_option("--duration", duration, "stop after S seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  int wait_readers = 0;
  double wait_timeout = 10.0;
  cli.add_option("--wait-readers", wait_readers,
                 "start publishing once N readers matched (or --wait-timeout passed)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--wait-timeout", wait_timeout, "longest wait for --wait-readers, s")
      ->check(CLI::NonNegativeNumber);
  return app::run(cli, argc, argv, "glove", common, [&] {
    GloveConfig config = load_config(common.config);
    if (device && port) {
      throw ConfigError("command line", "--port", std::to_string(*port) + " with --device " + *device,
                        "--device (a serial CyberGlove) or --port (glove datagrams), not both");
    }
    if (device) config.source = "cyberglove";
    if (port) config.source = "udp";
    if (!source.empty()) {
      if ((source[0] == "synthetic" || source[0] == "cyberglove" || source[0] == "udp") &&
          source.size() == 1) {
        config.source = source[0];
      } else if (source[0] == "replay" && source.size() == 2) {
        config.source = "replay";
        config.replay_path = source[1];
      } else {
        throw ConfigError("command line", "--source", source[0] + (source.size() > 1 ? " " + source[1] : ""),
                          "synthetic, replay SESSION, cyberglove or udp");
      }
    }
    if (device) config.cyberglove.driver.device = *device;
    if (baud) config.cyberglove.driver.baud = *baud;
    if (mode) config.cyberglove.driver.stream = *mode == "stream";
    if (rate && config.source == "cyberglove") {
      if (*rate > 150.0) {
        throw ConfigError("command line", "--rate", std::to_string(*rate),
                          "at most 150 Hz for a CyberGlove (its interface unit's fastest)");
      }
      config.cyberglove.driver.rate_hz = *rate;
    }
    if (port) config.udp.port = *port;
    if (bind) {
      if (!gloves::is_ipv4_address(*bind)) {
        throw ConfigError("command line", "--bind", *bind, "an IPv4 address (127.0.0.1, 0.0.0.0)");
      }
      config.udp.bind = *bind;
    }
    // An option of one source given with another is a mistake worth saying.
    const auto only_for = [&](bool given, const char* option, const char* for_source) {
      if (given && config.source != for_source) {
        throw ConfigError("command line", option, "given with --source " + config.source,
                          std::string("an option of --source ") + for_source + " only");
      }
    };
    only_for(device.has_value(), "--device", "cyberglove");
    only_for(baud.has_value(), "--baud", "cyberglove");
    only_for(mode.has_value(), "--mode", "cyberglove");
    only_for(port.has_value(), "--port", "udp");
    only_for(bind.has_value(), "--bind", "udp");
    if (rate && config.source == "udp") {
      if (*rate > 1000.0) {
        throw ConfigError("command line", "--rate", std::to_string(*rate),
                          "at most 1000 samples a second for glove datagrams");
      }
      config.udp.rate_hz = *rate;
    }
    if (config.source == "replay" && config.replay_path.empty()) {
      throw ConfigError(common.config.empty() ? "command line" : common.config, "replay.path",
                        "nothing", "a session folder or glove.csv for the replay source");
    }
    if (script) config.script = *script;
    if (speed) config.replay_speed = *speed;
    if (rate) config.rate_hz = *rate;
    if (op) config.op = *op;
    if (duration) config.duration_s = *duration;
    config.wait_readers = wait_readers;
    config.wait_timeout_s = wait_timeout;
    try {
      GloveComponent glove(config, {common.domain, common.qos,
                                    app::instance_name(common, "glove")});
      glove.run();
    } catch (const InputError& e) {  // a malformed session file: file and line
      log::error(e.what());
      return app::kExitFailure;
    }
    return app::kExitOk;
  });
}
