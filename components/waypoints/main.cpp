// teleop-waypoints: records a hand's 18 waypoints for paper 2's gesture mapping (the paper's
// "signal mixer" step; docs/waypoints.md). A terminal tool: the keys move one motor at a time,
// the hand shows every value live (teleop/hand/command to teleop-hand-server --hand adapt),
// its measured motors come back on teleop/hand/state, and the table is written atomically as
// a waypoint file that a mapping config names with gesture.waypoints_file. The editing is
// teleop::waypoints::WaypointEditor (pure); this component moves its output to DDS and the
// terminal's bytes to it.

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "teleop/app/app.hpp"
#include "teleop/app/field_options.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/config/field_table.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/config/learned_config.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/session/session.hpp"
#include "teleop/waypoints/editor.hpp"
#include "teleop/waypoints/terminal.hpp"

namespace teleop::waypoints_tool {
namespace {

using waypoints::Motors;

struct Settings {
  double fine_step = 0.01;    // motor units per key
  double coarse_step = 0.05;  // motor units per key; also the largest change per command
  double max_speed = 0.5;     // motor units/s: how fast the commanded motors may move
  double preview_s = 4.0;     // s: one preview sweep p 0 -> 1 -> 0
  double rate_hz = 50.0;      // commands per second
};

/// Every key of --config, once: the loader, the command-line options, --print-config and
/// config/components/waypoints.yaml all come from it.
const config::FieldTable<Settings>& settings_table() {
  static const config::FieldTable<Settings> t =
      config::FieldTable<Settings>()
          .number("fine_step", &Settings::fine_step, "motor units", {0.0001, 0.2},
                  "one fine step of a key; at most coarse_step")
          .option("--fine-step")
          .number("coarse_step", &Settings::coarse_step, "motor units", {0.0001, 0.2},
                  "one coarse step of a key, and the most any motor's command changes from one "
                  "published command to the next")
          .option("--coarse-step")
          .number("max_speed", &Settings::max_speed, "motor units/s", {0.01, 2.0},
                  "how fast the commanded motors move toward what the keys set (a recalled "
                  "waypoint, the preview)")
          .option("--max-speed")
          .number("preview_s", &Settings::preview_s, "s", {0.5, 60.0},
                  "one preview sweep of a gesture, p 0 -> 1 -> 0")
          .option("--preview-s")
          .number("rate_hz", &Settings::rate_hz, "Hz", {20.0, 200.0},
                  "commands published per second (the hand server's command timeout is 200 ms)")
          .option("--rate");
  return t;
}

constexpr const char* kSettingsHeader =
    "# teleop-waypoints configuration (--config): every key with its built-in default, unit,\n"
    "# range and meaning. The command line's --fine-step, --coarse-step, --max-speed,\n"
    "# --preview-s and --rate override them. The tool, its keys and the file it writes:\n"
    "# docs/waypoints.md. Printed by teleop-waypoints --print-config.\n";

Settings load_settings(const std::string& path) {
  Settings s;
  if (path.empty()) return s;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  settings_table().read(root, s);
  if (s.fine_step > s.coarse_step) {
    root.fail("fine_step", format_double(s.fine_step),
              "at most coarse_step (" + format_double(s.coarse_step) + ")");
  }
  root.finish();
  return s;
}

/// How a session ended, for the lines printed once the terminal is back.
struct Outcome {
  std::uint64_t published = 0;
  std::string written;  // the file last written; "" when none
  bool unsaved = false;
};

class WaypointsComponent {
 public:
  WaypointsComponent(const waypoints::EditorConfig& editor, const gesture::Waypoints& source,
                     bool blank, const hand::HandProfile& profile, const Settings& settings,
                     std::string out_file, const dds::ParticipantOptions& options)
      : editor_(editor, source, blank),
        profile_(profile),
        settings_(settings),
        out_file_(std::move(out_file)),
        name_(options.name),
        mode_(profile.accepts(hand::CommandMode::kGesture) ? MODE_GESTURE : MODE_DIRECT),
        participant_(options),
        writer_(participant_, dds::kHandCommand),
        state_reader_(participant_, dds::kHandState,
                      [this](const HandState& s, const dds::SampleMeta&) { on_state(s); }) {}
  WaypointsComponent(const WaypointsComponent&) = delete;
  WaypointsComponent& operator=(const WaypointsComponent&) = delete;

  /// Commands published so far.
  std::uint64_t published() const { return seq_.load(); }

  /// Runs the session until `q`, Ctrl-C or SIGINT/SIGTERM: this thread reads the keys and
  /// draws the screen, a thread of its own publishes the commands at rate_hz, so that a slow
  /// or stalled terminal never stalls the command stream. @throws on a terminal or DDS error
  /// (the publishing thread is stopped first).
  Outcome run(const waypoints::RawTerminal& terminal) {
    std::atomic<bool> stop{false};
    std::thread publisher([this, &stop] { publish_loop(stop); });
    // Stops and joins the publisher on every way out of this scope.
    struct Joiner {
      std::atomic<bool>& stop;
      std::thread& thread;
      ~Joiner() {
        stop = true;
        thread.join();
      }
    } joiner{stop, publisher};
    std::int64_t next_draw = monotonic_ns();
    bool dirty = true;
    while (!shutdown_requested()) {
      pollfd in{STDIN_FILENO, POLLIN, 0};
      const int ready = poll(&in, 1, 20);
      if (ready > 0 && (in.revents & POLLIN) == 0 &&
          (in.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
        log::warn("the terminal is gone: ending the session");
        break;
      }
      if (ready > 0 && (in.revents & POLLIN) != 0) {
        char buf[64];
        const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
        if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) {
          log::warn("the terminal is gone: ending the session");
          break;
        }
        if (n > 0 && !on_bytes(buf, static_cast<std::size_t>(n))) break;
        dirty = true;
      }
      const std::int64_t t = monotonic_ns();
      if (dirty || t >= next_draw) {
        std::string screen;
        {
          const waypoints::HandView v = view();
          const std::lock_guard lock(editor_mutex_);
          screen = waypoints::render(editor_, v);
        }
        (void)terminal.write(screen);
        dirty = false;
        next_draw = t + 100 * kNsPerMs;
      }
    }
    const std::lock_guard lock(editor_mutex_);
    return {seq_.load(), written_, editor_.unsaved()};
  }

 private:
  /// The keys in `bytes`; false when one of them ends the session.
  bool on_bytes(const char* bytes, std::size_t n) {
    for (const waypoints::Key key : keys_.feed(bytes, n)) {
      waypoints::Request r;
      {
        const std::lock_guard lock(editor_mutex_);
        r = editor_.handle(key);
      }
      if (r == waypoints::Request::kWrite) write_table();
      if (r == waypoints::Request::kQuit) return false;
    }
    return true;
  }

  void on_state(const HandState& s) {
    const std::lock_guard lock(mutex_);
    last_state_ns_ = monotonic_ns();
    state_status_ = session::hand_status_name(s.status());
    state_source_ = s.command_source().c_str();
    state_writers_ = s.command_writers();
    if (s.joints().size() == waypoints::kMotors) {
      Motors m{};
      std::copy(s.joints().begin(), s.joints().end(), m.begin());
      measured_ = m;
      wrong_size_.reset();
    } else {
      wrong_size_ = s.joints().size();
    }
  }

  void publish_loop(const std::atomic<bool>& stop) {
    const std::int64_t period = static_cast<std::int64_t>(1e9 / settings_.rate_hz);
    std::int64_t last = monotonic_ns();
    std::int64_t next = last;
    while (!stop) {
      next += period;
      const std::int64_t now = monotonic_ns();
      if (next > now) std::this_thread::sleep_for(std::chrono::nanoseconds(next - now));
      const std::int64_t t = monotonic_ns();
      if (next < t - period) next = t;  // after a stall: no burst of commands to catch up
      on_tick(static_cast<double>(t - last) * 1e-9);
      last = t;
    }
  }

  /// Publishes nothing before the hand's measured motors are known: the first command is
  /// where the hand is, so starting the tool never moves the hand.
  void on_tick(double dt_s) {
    std::optional<Motors> measured;
    {
      const std::lock_guard lock(mutex_);
      measured = measured_;
    }
    HandCommand c;
    {
      const std::lock_guard lock(editor_mutex_);
      if (!started_) {
        if (!measured) return;
        editor_.start_from(*measured);
        started_ = true;
      }
      const Motors& out = editor_.tick(dt_s);
      c.grasp_type(static_cast<std::int32_t>(editor_.gesture_index() + 1));
      c.progress(editor_.preview_p().value_or(editor_.level_p()));
      c.joints(std::vector<double>(out.begin(), out.end()));
    }
    c.header().seq(seq_.load());
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(c.header().stamp_ns());
    c.header().source(name_);
    c.mode(mode_);
    if (!writer_.write(c)) {
      const std::lock_guard lock(editor_mutex_);
      notice_ = "a hand command write failed";
    }
    ++seq_;
  }

  /// Writes the table (copied under the lock: the file's fsync never holds up a command).
  void write_table() {
    gesture::Waypoints table;
    {
      const std::lock_guard lock(editor_mutex_);
      if (const std::string missing = editor_.missing(); !missing.empty()) {
        notice_ = "not written: missing " + missing + " (capture them first)";
        return;
      }
      table = editor_.table();
    }
    std::string notice;
    bool written = false;
    try {
      const std::string comment =
          "Waypoints of hand '" + profile_.name +
          "' for paper 2's gesture mapping, written by teleop-waypoints (docs/waypoints.md).\n"
          "Per gesture, the 12 motor commands at p = 0, 0.2, ..., 1. A mapping config uses them\n"
          "with  gesture: {waypoints_file: THIS_FILE}  (relative to the mapping config's folder)";
      write_file_atomic(out_file_, config::waypoints_file_text(table, comment));
      (void)config::load_waypoints_file(out_file_);  // what the mapper will read
      notice = "written " + out_file_ + " (18 waypoints)";
      written = true;
    } catch (const Error& e) {
      notice = std::string("not written: ") + e.what();
    }
    const std::lock_guard lock(editor_mutex_);
    notice_ = notice;
    if (written) {
      // Keys are handled on this thread only: the table is still the one written.
      editor_.mark_written();
      written_ = out_file_;
    }
  }

  waypoints::HandView view() {
    waypoints::HandView v;
    {
      const std::lock_guard lock(mutex_);
      v.measured = measured_;
      v.status = state_status_;
      v.command_source = state_source_;
      v.command_writers = state_writers_;
      const double age_s = static_cast<double>(monotonic_ns() - last_state_ns_) * 1e-9;
      if (!v.status.empty() && age_s > 0.5) {
        v.status += " (no state for " + format_double(std::round(age_s * 10.0) / 10.0) + " s)";
      }
      if (wrong_size_) {
        v.status += " (the hand reports " + std::to_string(*wrong_size_) +
                    " joints, not 12 motors: not publishing)";
      }
    }
    v.obeys_us = v.command_source == name_;
    v.published = seq_.load();
    v.hand = "'" + profile_.name + "', 12 motors";
    v.out_file = out_file_;
    const std::lock_guard lock(editor_mutex_);
    v.publishing = started_;
    v.notice = notice_;
    return v;
  }

  std::mutex editor_mutex_;  // guards the editor, started_ and the two strings below
  waypoints::WaypointEditor editor_;
  bool started_ = false;
  std::string notice_, written_;
  waypoints::KeyDecoder keys_;  // the key thread's only
  hand::HandProfile profile_;
  Settings settings_;
  std::string out_file_;
  std::string name_;
  MappingMode mode_;
  std::atomic<std::uint64_t> seq_{0};  // commands published
  std::mutex mutex_;  // guards the hand state below, written by the reader's thread
  std::optional<Motors> measured_;
  std::optional<std::size_t> wrong_size_;
  std::int64_t last_state_ns_ = 0;  // CLOCK_MONOTONIC, ns
  std::string state_status_, state_source_;
  unsigned state_writers_ = 0;
  // DDS entities last: the reader calls back into the members above, and is destroyed first.
  dds::Participant participant_;
  dds::Writer<HandCommandPubSubType> writer_;
  dds::Reader<HandStatePubSubType> state_reader_;
};

}  // namespace
}  // namespace teleop::waypoints_tool

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::waypoints_tool;
  CLI::App cli{
      "teleop-waypoints: record a hand's 18 waypoints for paper 2's gesture mapping, live on "
      "the hand (teleop/hand/command to teleop-hand-server --hand adapt); docs/waypoints.md"};
  cli.footer(
      "Keys: 0-9 a b or left/right select a motor; up/down or + - a fine step, PgUp/PgDn or ] [ "
      "a coarse step; g G the gesture, w W the waypoint (p = 0, 0.2, ..., 1); l go to the "
      "waypoint; c or Enter capture it; p preview the gesture (p 0 -> 1 -> 0); u undo, r redo; "
      "s write the file; q quit (twice with captures not written); Ctrl-C quit writing nothing.\n"
      "Stop teleop-mapper first: the hand obeys one command writer (docs/waypoints.md). On exit "
      "the tool stops publishing: the hand server holds, then goes to its safe pose.");
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string hand_profile = "adapt";
  cli.add_option("--hand", hand_profile,
                 "the hand: adapt (default) or a profile file of 12 motors taking gesture "
                 "commands (docs/hands.md)")
      ->capture_default_str();
  std::string from;
  cli.add_option("--from", from,
                 "where the waypoints start: a mapping config (its gesture.waypoints or "
                 "gesture.waypoints_file; config/mapping/adapt_manus.yaml) or a waypoint file; "
                 "default: the built-in ADAPT waypoints");
  bool blank = false;
  cli.add_flag("--blank", blank,
               "start with no waypoint: all 18 must be captured before the file is written");
  std::string out;
  cli.add_option("--out", out, "the waypoint file `s` writes (atomically)")->required();
  const app::FieldOptions<Settings> overrides(cli, settings_table(), Settings{}, kSettingsHeader);
  return app::run(cli, argc, argv, "waypoints", common, [&] {
    Settings settings = load_settings(common.config);
    overrides.apply(settings);
    if (settings.fine_step > settings.coarse_step) {
      throw ConfigError("command line", "--fine-step", format_double(settings.fine_step),
                        "at most the coarse step (" + format_double(settings.coarse_step) + ")");
    }
    // Found out now, not after a session of captures.
    const std::filesystem::path out_dir = std::filesystem::path(out).parent_path();
    const std::string folder = out_dir.empty() ? "." : out_dir.string();
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec) || access(folder.c_str(), W_OK) != 0) {
      throw ConfigError("command line", "--out", "'" + out + "'",
                        "a file in an existing folder this user may write (" + folder + ")");
    }
    const hand::HandProfile profile = config::resolve_hand_profile(hand_profile);
    if (profile.joint_count() != waypoints::kMotors || profile.units != hand::JointUnits::kMotor ||
        !(profile.accepts(hand::CommandMode::kGesture) ||
          profile.accepts(hand::CommandMode::kDirect))) {
      throw ConfigError("command line", "--hand", profile.describe(),
                        "a hand of 12 motors (motor units) taking gesture commands, as paper 2's "
                        "gesture mapping drives");
    }
    const gesture::Waypoints source = from.empty()
                                          ? gesture::default_adapt_waypoints()
                                          : config::load_mapping_config(from).learned.waypoints;
    waypoints::EditorConfig editor;
    for (std::size_t m = 0; m < waypoints::kMotors; ++m) {
      editor.min[m] = profile.joints[m].range.min;
      editor.max[m] = profile.joints[m].range.max;
      editor.names[m] = profile.joints[m].name;
    }
    editor.fine_step = settings.fine_step;
    editor.coarse_step = settings.coarse_step;
    editor.max_speed = settings.max_speed;
    editor.preview_s = settings.preview_s;
    if (isatty(STDIN_FILENO) == 0) {
      throw Error(
          "standard input is not a terminal: teleop-waypoints is interactive, run it "
          "in a terminal (docs/waypoints.md)");
    }
    WaypointsComponent tool(editor, source, blank, profile, settings, out,
                            {common.domain, common.qos, app::instance_name(common, "waypoints")});
    (void)shutdown_requested();  // from here a signal ends the loop, which restores the terminal
    constexpr const char* kStopped =
        " commands: the hand server holds the last one for its command_timeout_ms (200 ms by "
        "default), then ramps the hand to its safe pose (safe_pose_after_ms, 1 s, later)";
    Outcome outcome;
    try {
      const waypoints::RawTerminal terminal(STDIN_FILENO, STDOUT_FILENO);
      outcome = tool.run(terminal);
    } catch (const std::exception&) {
      // The terminal is back (its guard is gone); say what the hand does before the error.
      log::warn("stopped publishing teleop/hand/command after ", tool.published(), kStopped);
      throw;
    }
    log::info("stopped publishing teleop/hand/command after ", outcome.published, kStopped);
    if (!outcome.written.empty()) log::info("waypoints written to ", outcome.written);
    if (outcome.unsaved) {
      log::warn("captures not written: ", out, " keeps what it held");
    } else if (outcome.written.empty()) {
      log::info("nothing written");
    }
    return app::kExitOk;
  });
}
