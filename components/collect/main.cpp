// teleop-collect: guides an operator through paper 2's data collection, live on teleop/glove
// (20 joint angles), and writes a labelled data set (docs/dataset.md): the glove session as
// teleop-record writes it, labels.csv and dataset.yaml. The protocol and the labelling are
// teleop::collect::Collector (pure); this component moves glove samples to it and to the
// session writer, its prompts to the terminal and to teleop/collect/prompt (which a scripted
// operator, `teleop-glove --operator gesture --script collect`, follows), and the direct
// steps' motor settings to the hand (teleop/hand/command, teleop-hand-server --hand adapt).

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/app/host.hpp"
#include "teleop/collect/collect_loop.hpp"
#include "teleop/collect/collector.hpp"
#include "teleop/collect/prompt_text.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dataset/dataset.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/session/session.hpp"
#include "teleop/waypoints/terminal.hpp"

namespace teleop::collect_tool {
namespace {

using collect::Phase;

struct Settings {
  collect::ProtocolConfig protocol;
  double stall_s = 2.0;     // pause when no glove sample came for this long
  double max_speed = 0.5;   // motor units/s the hand's commanded motors may move
  double rate_hz = 50.0;    // hand commands per second
  double flush_s = 1.0;     // the session reaches the disk at least this often
};

Settings load_settings(const std::string& path) {
  Settings s;
  if (path.empty()) return s;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  collect::ProtocolConfig& p = s.protocol;
  root.get<int>("classifier_repetitions", p.classifier_repetitions, config::int_in_range(0, 1000));
  root.get<int>("progress_repetitions", p.progress_repetitions, config::int_in_range(0, 1000));
  root.get<int>("direct_pairs", p.direct_pairs, config::int_in_range(0, 100000));
  int seed = static_cast<int>(p.seed);
  root.get<int>("seed", seed, config::int_in_range(0, 1 << 30));
  p.seed = static_cast<std::uint64_t>(seed);
  root.get<double>("prepare_s", p.prepare_s, config::in_range(0.05, 600.0));
  root.get<double>("move_s", p.move_s, config::in_range(0.05, 600.0));
  root.get<double>("settle_s", p.settle_s, config::in_range(0.05, 600.0));
  root.get<double>("hold_s", p.hold_s, config::in_range(0.05, 600.0));
  root.get<double>("match_s", p.match_s, config::in_range(0.05, 600.0));
  root.get<double>("stall_s", s.stall_s, config::in_range(0.1, 60.0));
  root.get<double>("max_speed", s.max_speed, config::in_range(0.01, 2.0));
  root.get<double>("rate_hz", s.rate_hz, config::in_range(20.0, 200.0));
  root.finish();
  return s;
}

class CollectComponent {
 public:
  CollectComponent(const Settings& settings, std::string out_dir, dataset::Info info,
                   std::optional<hand::HandProfile> hand, bool keys,
                   const dds::ParticipantOptions& options)
      : settings_(settings),
        info_(std::move(info)),
        hand_(std::move(hand)),
        keys_(keys),
        name_(options.name),
        domain_(options.domain),
        collector_(settings.protocol, settings.stall_s, monotonic_ns()),
        session_(out_dir, {app::hostname("unknown"), options.qos_file.empty() ? "built-in default.xml" : options.qos_file,
                           PROJECT_VERSION, options.domain, {session::TopicId::kGlove}}),
        participant_(options),
        prompt_writer_(participant_, dds::kCollectPrompt) {
    dataset::write_dataset_yaml(session_.dir(), info_, {}, dataset::Status::kCollecting);
    if (hand_) {
      command_writer_.emplace(participant_, dds::kHandCommand);
      state_reader_.emplace(participant_, dds::kHandState,
                            [this](const HandState& s, const dds::SampleMeta&) { on_state(s); });
    }
    // Only to count the prompt writers: another collector on the domain would prompt too.
    prompt_reader_.emplace(participant_, dds::kCollectPrompt,
                           [](const CollectPrompt&, const dds::SampleMeta&) {});
    // Last: the reader calls back into everything above.
    glove_reader_.emplace(participant_, dds::kGlove,
                          // Stamped at delivery, as teleop-record does (its comment says why).
                          [this](const GloveSample& s, const dds::SampleMeta&) {
                            on_glove(s, realtime_ns());
                          },
                          dds::ReaderOptions{.apply_delay = false});
  }
  CollectComponent(const CollectComponent&) = delete;
  CollectComponent& operator=(const CollectComponent&) = delete;

  /// Runs the protocol until it is done, `q`, Ctrl-C or SIGINT/SIGTERM. Returns how it ended;
  /// finish() then keeps what is complete.
  std::string run(const waypoints::RawTerminal* terminal) {
    log::info("collecting into ", session_.dir(), ": ", collector_.steps().size(),
              " steps (", settings_.protocol.classifier_repetitions, " classifier motions and ",
              settings_.protocol.progress_repetitions, " progress rounds per gesture, ",
              settings_.protocol.direct_pairs, " direct pairs), about ", collect::tenths_text(collect::planned_s(settings_.protocol) / 60.0),
              " min; QoS: ", participant_.qos_source());
    collect::CollectLoop loop(
        {.command_period_ns = static_cast<std::int64_t>(1e9 / settings_.rate_hz),
         .flush_period_ns = duration_ns(settings_.flush_s)},
        settings_.protocol, hand_.has_value(), terminal != nullptr, monotonic_ns());
    bool quit = false;
    std::string ended = "the protocol is done";
    while (!quit) {
      if (shutdown_requested()) {
        ended = "stopped by a signal";
        break;
      }
      if (terminal != nullptr) {
        pollfd in{STDIN_FILENO, POLLIN, 0};
        const int ready = poll(&in, 1, 10);
        if (ready > 0 && (in.revents & POLLIN) != 0) {
          char buf[64];
          const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
          if (n == 0) {
            ended = "the terminal is gone";
            break;
          }
          if (n > 0 && on_keys(buf, static_cast<std::size_t>(n))) {
            ended = "stopped by the operator";
            break;
          }
        } else if (ready > 0 && (in.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
          ended = "the terminal is gone";
          break;
        }
      } else if (wait_for_shutdown(10 * kNsPerMs)) {
        ended = "stopped by a signal";
        break;
      }
      const std::int64_t now = monotonic_ns();
      collect::Prompt p;
      bool changed = false;
      std::size_t labels = 0;
      {
        const std::lock_guard lock(mutex_);
        if (problem_) {  // a sample not recorded: paused with the reason (again if it recurs)
          collector_.pause(now, *problem_);
          problem_.reset();
          if (!keys_) quit = true;  // nobody to resume it
        }
        changed = collector_.tick(now);
        p = collector_.prompt(now);
        labels = collector_.labels().size();
      }
      const collect::LoopActions act = loop.step(
          {.now_ns = now, .prompt = &p, .changed = changed, .labels = labels,
           .prompt_writers = prompt_reader_->matched()});
      if (act.publish_prompt) publish_prompt(p);
      if (act.publish_command) publish_command(p, act.command_dt_s);
      if (act.write_labels) write_labels();
      if (act.flush) session_.flush();
      if (act.other_collectors > 0) {
        const std::lock_guard lock(mutex_);
        problem_ = std::to_string(act.other_collectors) +
                   " other teleop-collect prompting on teleop/collect/prompt (domain " +
                   std::to_string(domain_) +
                   "): a scripted operator would follow both; stop the other one";
      }
      if (act.draw) (void)terminal->write(screen(p));
      for (const collect::LogLine& l : act.log) {
        if (l.level == collect::NoticeLevel::kInfo) {
          log::info(l.text);
        } else {
          log::warn(l.text);
        }
      }
      if (act.done) break;
      if (quit) ended = p.notice;
    }
    publish_done();
    return ended;
  }

  /// Stops recording and writes what is complete: the session, labels.csv, then dataset.yaml
  /// with status complete; reads it back as teleop-train will. Returns the exit code.
  int finish(const std::string& ended) {
    glove_reader_.reset();  // no sample after this
    std::vector<dataset::Label> labels;
    dataset::Info info;
    std::size_t steps = 0, replays = 0, redos = 0;
    {
      const std::lock_guard lock(mutex_);
      labels = collector_.labels();
      info = marked_info();
      steps = collector_.steps().size();
      replays = collector_.replays();
      redos = collector_.redos();
    }
    session_.finish();
    dataset::write_labels(session_.dir(), labels);
    dataset::write_dataset_yaml(session_.dir(), info, dataset::count(labels),
                                dataset::Status::kComplete);
    const dataset::Counts n = dataset::count(labels);
    log::info(ended, ": kept ", labels.size(), " of ", steps, " labels (", n.classifier,
              " classifier, ", n.progress, " progress, ", n.direct, " direct), ", replays,
              " phases played again for too few samples, ", redos, " redos; ", received_,
              " glove samples, ", refused_, " not recorded; data set ", session_.dir());
    if (hand_) {
      log::info("stopped publishing teleop/hand/command after ", command_seq_,
                " commands: the hand server holds the last one, then ramps the hand to its "
                "safe pose");
    }
    try {
      const dataset::Dataset d = dataset::read_dataset(session_.dir());
      log::info("checked: the data set reads back whole (", d.glove.size(), " glove samples, ",
                d.labels.size(), " labels); train with teleop-train --data ", session_.dir());
    } catch (const Error& e) {
      log::warn("the data set is written, but teleop-train and teleop-eval will refuse it: ",
                e.what());
      return app::kExitFailure;
    }
    return app::kExitOk;
  }

 private:
  /// True when a key ends the collection.
  bool on_keys(const char* bytes, std::size_t n) {
    const std::int64_t now = monotonic_ns();
    const std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < n; ++i) {
      const char c = bytes[i];
      if (c == 0x1b) return false;  // an escape sequence (arrows, ...): the rest of the read
      if (c == 'q' || c == 0x03) return true;
      if (c == ' ') collector_.toggle_pause(now);
      if (c == 'r') collector_.redo(now);
      if (c == '\r' || c == '\n') collector_.confirm(now);
    }
    return false;
  }

  void on_glove(const GloveSample& s, std::int64_t recv_ns) {
    const std::int64_t now = monotonic_ns();
    const std::lock_guard lock(mutex_);
    ++received_;
    std::string why;
    if (s.model() != GLOVE_JOINT_ANGLES20 || s.values().size() != dataset::kAngles) {
      why = "a glove sample from '" + std::string(s.header().source()) + "' of model " +
            session::glove_model_name(s.model()) + " with " + std::to_string(s.values().size()) +
            " values: this data set needs joint_angles20 (20 angles, rad)";
    } else if (!std::all_of(s.values().begin(), s.values().end(),
                            [](double v) { return std::isfinite(v); })) {
      why = "a glove sample (seq " + std::to_string(s.header().seq()) + ") with a non-finite angle";
    } else if (last_seq_ && s.header().seq() <= *last_seq_) {
      why = "glove seq " + std::to_string(s.header().seq()) + " after " + std::to_string(*last_seq_) +
            " from '" + std::string(s.header().source()) +
            "': a second glove, or the glove restarted (a data set holds one glove recording)";
    }
    if (!why.empty()) {
      ++refused_;
      if (!problem_) problem_ = "not recorded: " + why;
      return;
    }
    last_seq_ = s.header().seq();
    // A glove says what it performs only when it is a synthetic operator (GloveSample.performed,
    // -1 from every device source): the data set is then SIMULATED, whatever --operator says.
    if (s.performed() >= 0 && !simulated_source_) simulated_source_ = std::string(s.header().source());
    session_.add(s, recv_ns);
    collector_.on_sample(s.header().seq(), now);
  }

  void on_state(const HandState& s) {
    const std::lock_guard lock(hand_mutex_);
    state_status_ = session::hand_status_name(s.status());
    if (s.joints().size() == dataset::kMotors) {
      dataset::Motors m{};
      std::copy(s.joints().begin(), s.joints().end(), m.begin());
      measured_ = m;
    }
  }

  void publish_prompt(const collect::Prompt& p) {
    CollectPrompt m;
    m.header().seq(prompt_seq_++);
    m.header().stamp_ns(realtime_ns());
    m.header().origin_stamp_ns(m.header().stamp_ns());
    m.header().source(name_);
    m.step(static_cast<std::uint32_t>(p.step));
    m.steps(static_cast<std::uint32_t>(p.steps));
    if (p.what != nullptr) {
      m.kind(static_cast<CollectKind>(static_cast<int>(p.what->kind)));
      m.gesture(p.what->gesture);
      m.level(p.what->level);
      m.repetition(p.what->repetition);
      if (p.what->kind == dataset::Kind::kDirect) {
        m.motors(std::vector<double>(p.what->motors.begin(), p.what->motors.end()));
      }
    }
    m.phase(static_cast<CollectPhase>(static_cast<int>(p.phase)));
    m.phase_s(p.phase_s);
    m.phase_elapsed_s(p.phase_elapsed_s);
    (void)prompt_writer_.write(m);
  }

  void publish_done() {
    collect::Prompt done;
    done.step = collector_.steps().size();
    done.steps = done.step;
    done.phase = Phase::kDone;
    for (int i = 0; i < 3; ++i) publish_prompt(done);
  }

  /// The direct steps' setting (the open hand otherwise), from where the hand is, at most
  /// max_speed per second; nothing before the hand's measured motors are known, so starting
  /// the tool never moves the hand.
  void publish_command(const collect::Prompt& p, double dt_s) {
    std::optional<dataset::Motors> measured;
    {
      const std::lock_guard lock(hand_mutex_);
      measured = measured_;
    }
    if (p.what == nullptr) return;  // the protocol is over: the hand stays where it is
    if (!commanded_) {
      if (!measured) return;
      commanded_ = *measured;
    }
    dataset::Motors goal{};
    if (p.what != nullptr && p.what->kind == dataset::Kind::kDirect) goal = p.what->motors;
    const double step = settings_.max_speed * dt_s;
    for (std::size_t i = 0; i < goal.size(); ++i) {
      const double lo = hand_->joints[i].range.min, hi = hand_->joints[i].range.max;
      const double g = std::clamp(goal[i], lo, hi);
      (*commanded_)[i] += std::clamp(g - (*commanded_)[i], -step, step);
    }
    HandCommand c;
    c.header().seq(command_seq_++);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(c.header().stamp_ns());
    c.header().source(name_);
    c.mode(MODE_DIRECT);
    c.joints(std::vector<double>(commanded_->begin(), commanded_->end()));
    (void)command_writer_->write(c);
  }

  void write_labels() {
    std::vector<dataset::Label> labels;
    dataset::Info info;
    {
      const std::lock_guard lock(mutex_);
      labels = collector_.labels();
      info = marked_info();
    }
    // The session first: every sample a label names is on disk before the label is.
    session_.flush();
    dataset::write_labels(session_.dir(), labels);
    dataset::write_dataset_yaml(session_.dir(), info, dataset::count(labels),
                                dataset::Status::kCollecting);
  }

  /// dataset.yaml's info (mutex_ held): the command line's, its notes opened with SIMULATED once
  /// a recorded sample came from a synthetic operator, as teleop-dataset simulate marks its own.
  dataset::Info marked_info() const {
    dataset::Info info = info_;
    if (simulated_source_) {
      info.notes = "SIMULATED operator (a scripted glove, '" + *simulated_source_ +
                   "', whose samples say what it performs; not a person)" +
                   (info_.notes.empty() ? std::string() : "; " + info_.notes);
    }
    return info;
  }

  std::string screen(const collect::Prompt& p) {
    collect::ScreenView v;
    v.operator_name = info_.operator_name;
    v.dir = session_.dir();
    v.prompt = &p;
    v.protocol = &settings_.protocol;
    {
      const std::lock_guard lock(hand_mutex_);
      if (hand_) v.hand_status = state_status_;
    }
    {
      const std::lock_guard lock(mutex_);
      v.labels = collector_.labels().size();
      v.received = received_;
      v.refused = refused_;
    }
    return collect::screen_text(v);
  }

  Settings settings_;
  dataset::Info info_;
  std::optional<hand::HandProfile> hand_;
  bool keys_;
  std::string name_;
  int domain_;
  std::mutex mutex_;  // guards the collector, the counters and problem_ (the glove reader's thread)
  collect::Collector collector_;
  std::optional<std::uint64_t> last_seq_;
  std::optional<std::string> simulated_source_;  // the synthetic glove recorded, if one was
  std::size_t received_ = 0, refused_ = 0;
  std::optional<std::string> problem_;
  session::SessionWriter session_;
  std::mutex hand_mutex_;  // guards the hand's state below (the state reader's thread)
  std::optional<dataset::Motors> measured_;
  std::string state_status_;
  std::optional<dataset::Motors> commanded_;  // the main loop's only
  std::uint64_t prompt_seq_ = 0, command_seq_ = 0;
  // DDS entities last: the readers call back into the members above, and go first.
  dds::Participant participant_;
  dds::Writer<CollectPromptPubSubType> prompt_writer_;
  std::optional<dds::Writer<HandCommandPubSubType>> command_writer_;
  std::optional<dds::Reader<HandStatePubSubType>> state_reader_;
  std::optional<dds::Reader<CollectPromptPubSubType>> prompt_reader_;
  std::optional<dds::Reader<GloveSamplePubSubType>> glove_reader_;
};

}  // namespace
}  // namespace teleop::collect_tool

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::collect_tool;
  CLI::App cli{
      "teleop-collect: guide an operator through paper 2's data collection live on teleop/glove "
      "and write a labelled data set (docs/dataset.md)"};
  cli.footer(
      "Keys (in a terminal): space pause/resume (the step starts over), r redo the last step "
      "(its label dropped), Enter confirm a direct match, q or Ctrl-C stop, keeping every "
      "completed label. Without a terminal the matches are confirmed by time (match_s), and a "
      "glove sample that cannot be recorded or a second collector on the domain ends the "
      "collection (a glove that stops publishing pauses it until it publishes again).\n"
      "Stop teleop-mapper first when the hand is driven: the hand obeys one command writer.");
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string out;
  cli.add_option("--out", out, "the data set folder to write (must not exist, or be empty)")
      ->required();
  dataset::Info info;
  cli.add_option("--operator", info.operator_name,
                 "the operator's name (1..64 of A-Z a-z 0-9 . _ -): the key of "
                 "leave-one-operator-out")
      ->required();
  std::optional<double> length, width;
  cli.add_option("--hand-length", length, "the operator's hand length, cm (wrist crease to "
                                          "middle fingertip)")
      ->check(CLI::Range(8.0, 30.0));
  cli.add_option("--hand-width", width, "the operator's hand width across the knuckles, cm")
      ->check(CLI::Range(4.0, 20.0));
  cli.add_option("--notes", info.notes, "free text kept in dataset.yaml");
  std::string hand_profile = "adapt";
  cli.add_option("--hand", hand_profile,
                 "the hand the direct steps drive: adapt (default), a profile file of 12 motors, "
                 "or none (show the settings only)")
      ->capture_default_str();
  std::optional<int> classifier, progress, direct, seed;
  std::optional<double> prepare, move, settle, hold, match, stall;
  cli.add_option("--classifier-repetitions", classifier, "motions per gesture (default 15)")
      ->check(CLI::Range(0, 1000));
  cli.add_option("--progress-repetitions", progress,
                 "rounds of the six levels per gesture (default 10)")
      ->check(CLI::Range(0, 1000));
  cli.add_option("--direct-pairs", direct, "motor settings to match (default 250)")
      ->check(CLI::Range(0, 100000));
  cli.add_option("--seed", seed, "seed of the direct settings (default 1)")
      ->check(CLI::Range(0, 1 << 30));
  cli.add_option("--prepare-s", prepare, "s to open the hand before a motion (default 1.5)")
      ->check(CLI::Range(0.05, 600.0));
  cli.add_option("--move-s", move, "s of a motion, open to closed (default 2)")
      ->check(CLI::Range(0.05, 600.0));
  cli.add_option("--settle-s", settle, "s to reach a level or a match before a hold (default 1.5)")
      ->check(CLI::Range(0.05, 600.0));
  cli.add_option("--hold-s", hold, "s of a labelled hold (default 1)")
      ->check(CLI::Range(0.05, 600.0));
  cli.add_option("--match-s", match, "longest s to match a direct setting (default 5)")
      ->check(CLI::Range(0.05, 600.0));
  cli.add_option("--stall-s", stall, "pause after this many s without a glove sample (default 2)")
      ->check(CLI::Range(0.1, 60.0));
  return app::run(cli, argc, argv, "collect", common, [&] {
    Settings settings = load_settings(common.config);
    collect::ProtocolConfig& p = settings.protocol;
    if (classifier) p.classifier_repetitions = *classifier;
    if (progress) p.progress_repetitions = *progress;
    if (direct) p.direct_pairs = *direct;
    if (seed) p.seed = static_cast<std::uint64_t>(*seed);
    if (prepare) p.prepare_s = *prepare;
    if (move) p.move_s = *move;
    if (settle) p.settle_s = *settle;
    if (hold) p.hold_s = *hold;
    if (match) p.match_s = *match;
    if (stall) settings.stall_s = *stall;
    if (p.classifier_repetitions + p.progress_repetitions + p.direct_pairs == 0) {
      throw ConfigError(common.config.empty() ? "command line" : common.config,
                        "--classifier-repetitions, --progress-repetitions, --direct-pairs",
                        "0, 0 and 0", "at least one step to collect");
    }
    collect::validate(p);
    if (!dataset::valid_operator_name(info.operator_name)) {
      throw ConfigError("command line", "--operator", "'" + info.operator_name + "'",
                        "1..64 of A-Z a-z 0-9 . _ - (not null)");
    }
    info.hand_length_cm = length;
    info.hand_width_cm = width;
    info.created = dataset::utc_text(realtime_ns());
    std::optional<hand::HandProfile> hand;
    if (hand_profile != "none") {
      hand::HandProfile profile = config::resolve_hand_profile(hand_profile);
      if (profile.joint_count() != dataset::kMotors || profile.units != hand::JointUnits::kMotor ||
          !profile.accepts(hand::CommandMode::kDirect)) {
        throw ConfigError("command line", "--hand", profile.describe(),
                          "a hand of 12 motors (motor units) taking direct commands, or none");
      }
      hand = std::move(profile);
    }
    // Found out now, not after a collection: the folder must be new (or empty).
    std::error_code ec;
    if (std::filesystem::exists(out, ec) &&
        !(std::filesystem::is_directory(out, ec) && std::filesystem::is_empty(out, ec))) {
      throw ConfigError("command line", "--out", "'" + out + "'",
                        "a folder that does not exist yet, or is empty (a data set is never "
                        "written over another)");
    }
    const bool keys = isatty(STDIN_FILENO) != 0;
    CollectComponent tool(settings, out, info, std::move(hand), keys,
                          {common.domain, common.qos, app::instance_name(common, "collect")});
    (void)shutdown_requested();  // from here a signal ends the loop, which keeps what is complete
    if (!keys) return tool.finish(tool.run(nullptr));
    std::string ended;
    {
      const waypoints::RawTerminal terminal(STDIN_FILENO, STDOUT_FILENO);
      ended = tool.run(&terminal);
    }  // the terminal is back before the summary is printed
    return tool.finish(ended);
  });
}
