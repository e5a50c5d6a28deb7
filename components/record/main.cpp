// teleop-record: records teleop/* topics into a session folder (teleop::session,
// docs/session.md): one CSV per topic and a manifest, flushed every second so that a recorder
// killed at any moment leaves a readable session. `--inspect DIR` checks a session and prints
// its summary. `--format mcap` writes the session as one MCAP file instead (teleop::session's
// McapSessionWriter, docs/foxglove.md), flushed and crash-safe the same way.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/app/host.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/mcap/mcap.hpp"
#include "teleop/session/mcap_session.hpp"
#include "teleop/session/session.hpp"

namespace teleop::record {
namespace {

struct RecordConfig {
  std::vector<std::string> topics{"all"};  // topic names (teleop/glove or glove) or "all"
  double duration_s = 0.0;                 // s; 0: until SIGINT/SIGTERM
  double flush_interval_s = 1.0;           // s: rows reach the disk at least this often
  std::string format = "csv";              // csv (a folder of CSV files) | mcap (one MCAP file)
};

RecordConfig load_config(const std::string& path) {
  RecordConfig c;
  if (path.empty()) return c;
  config::ConfigNode root = config::ConfigNode::load_file(path);
  root.get_list<std::string>("topics", c.topics, std::nullopt);
  root.get<double>("duration_s", c.duration_s, config::non_negative());
  root.get<double>("flush_interval_s", c.flush_interval_s, config::in_range(0.05, 60.0));
  root.get<std::string>("format", c.format, config::one_of({"csv", "mcap"}));
  root.finish();
  return c;
}

/// The names a topic is given by on the command line and in the config: its full name
/// (teleop/hand/command), the same without "teleop/" (hand/command) or its file's name
/// without ".csv" (hand_command).
std::vector<std::string> topic_names(const session::TopicInfo& t) {
  const std::string topic = t.topic;
  std::string file = t.file;
  file.resize(file.size() - 4);  // ".csv"
  std::vector<std::string> names{topic, topic.substr(std::string_view("teleop/").size())};
  if (file != names[1]) names.push_back(file);
  return names;
}

/// "all" or a list of names -> the topics; throws a ConfigError naming the bad one and
/// listing the valid names.
std::vector<session::TopicId> parse_topics(const std::vector<std::string>& names,
                                           const std::string& where) {
  std::vector<session::TopicId> ids;
  for (const std::string& n : names) {
    if (n == "all") {
      for (const auto& t : session::kTopics) ids.push_back(t.id);
      continue;
    }
    std::optional<session::TopicId> id;
    std::string valid = "all";
    for (const auto& t : session::kTopics) {
      const std::vector<std::string> aliases = topic_names(t);
      if (std::find(aliases.begin(), aliases.end(), n) != aliases.end()) id = t.id;
      valid += ", " + aliases[0] + " (or";
      for (std::size_t i = 1; i < aliases.size(); ++i) valid += " " + aliases[i];
      valid += ")";
    }
    if (!id) throw ConfigError(where, "topics", n, "one of " + valid);
    ids.push_back(*id);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

void print_summary(const std::vector<session::TopicSummary>& topics, const std::string& title) {
  std::printf("%s\n", title.c_str());
  std::printf("  %-22s %9s %9s %7s %6s %9s\n", "topic", "samples", "rate Hz", "lost", "gaps",
              "span s");
  for (const auto& t : topics) {
    const double span = t.samples > 1
                            ? static_cast<double>(t.last_recv_ns - t.first_recv_ns) * 1e-9
                            : 0.0;
    std::printf("  %-22s %9llu %9.1f %7llu %6llu %9.2f\n", session::info(t.id).topic,
                static_cast<unsigned long long>(t.samples), t.rate_hz(),
                static_cast<unsigned long long>(t.lost),
                static_cast<unsigned long long>(t.gaps), span);
    if (t.width_mismatch > 0) {
      std::printf("  %-22s %llu samples not written: their width differed from the first\n",
                  "", static_cast<unsigned long long>(t.width_mismatch));
    }
    if (t.sources > 1) {
      std::printf("  %-22s %llu sources in one file\n", "",
                  static_cast<unsigned long long>(t.sources));
    }
    if (t.restarts > 0) {
      std::printf("  %-22s %llu seq restarts (a restarted publisher), not counted as lost\n", "",
                  static_cast<unsigned long long>(t.restarts));
    }
    if (t.duplicates > 0) {
      std::printf("  %-22s %llu repeated seq numbers, not counted as lost\n", "",
                  static_cast<unsigned long long>(t.duplicates));
    }
  }
  std::fflush(stdout);
}

/// Where an MCAP session goes: `out` itself when it names a .mcap file, else the file
/// session.mcap in the session folder `out` (created; it must not exist or be empty, as for
/// a CSV session). @throws teleop::Error naming the path.
std::string mcap_path(const std::string& out) {
  namespace fs = std::filesystem;
  if (out.size() > 5 && out.compare(out.size() - 5, 5, ".mcap") == 0) return out;
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) throw Error(out + ": exists and is not a folder");
    if (!fs::is_empty(out, ec))
      throw Error(out + ": the folder is not empty; choose a new session folder");
  } else if (!fs::create_directories(out, ec)) {
    throw Error(out + ": cannot create the session folder: " + ec.message());
  }
  return out + "/" + session::kMcapFile;
}

/// The session being written: a folder of CSV files or one MCAP file.
std::unique_ptr<session::SessionSink> open_session(const std::string& format, const std::string& out,
                                                   session::RecordingInfo info) {
  if (format == "mcap") {
    return std::make_unique<session::McapSessionWriter>(mcap_path(out), std::move(info));
  }
  return std::make_unique<session::SessionWriter>(out, std::move(info));
}

/// The observer of the wire: every selected topic into one session.
class RecordComponent {
 public:
  RecordComponent(const RecordConfig& config, const std::vector<session::TopicId>& topics,
                  const std::string& out_dir, const dds::ParticipantOptions& options)
      : config_(config),
        session_(open_session(
            config.format, out_dir,
            {app::hostname("unknown"),
             options.qos_file.empty() ? "built-in default.xml" : options.qos_file,
             PROJECT_VERSION, options.domain, topics})),
        participant_(options) {
    for (session::TopicId id : topics) subscribe(id);
  }
  RecordComponent(const RecordComponent&) = delete;
  RecordComponent& operator=(const RecordComponent&) = delete;

  void run() {
    log::info("recording ", topic_list(), " into ", session_->location(),
              " (QoS: ", participant_.qos_source(), ")");
    const std::int64_t start = monotonic_ns();
    const std::int64_t flush_ns = duration_ns(config_.flush_interval_s);
    // duration_ns clamps (--duration 1e300): start + it cannot overflow.
    const std::int64_t end = config_.duration_s > 0 ? start + duration_ns(config_.duration_s)
                                                    : std::numeric_limits<std::int64_t>::max();
    std::int64_t next_progress = start + 5 * kNsPerS;
    while (monotonic_ns() < end) {
      if (wait_for_shutdown(std::min(flush_ns, std::max<std::int64_t>(end - monotonic_ns(), 0)))) {
        break;
      }
      try {
        session_->flush();
      } catch (const Error& e) {  // a full disk, a removed drive: the recording ends here
        throw Error(std::string("recording stopped: ") + e.what() +
                    "; the session keeps what reached the disk before, whole samples only "
                    "(teleop-record --inspect " + session_->location() + ")");
      }
      if (monotonic_ns() >= next_progress) {
        next_progress += 5 * kNsPerS;
        std::ostringstream line;
        for (const auto& t : session_->summary()) {
          line << ' '
               << (config_.format == "mcap" ? session::info(t.id).topic : session::info(t.id).file)
               << ' ' << t.samples;
        }
        log::info("recorded", line.str());
      }
    }
    stop_readers();
    const auto summary = session_->finish();
    print_summary(summary, "session " + session_->location() + " (complete)");
  }

 private:
  void subscribe(session::TopicId id) {
    using session::TopicId;
    constexpr dds::ReaderOptions kWire{.apply_delay = false};  // record the wire as it is
    // recv_ns: when the sample is delivered here, not Fast DDS's reception time. A reliable
    // reader delivers in sequence order, so a sample repaired after a loss (or one in flight
    // when the reader matched) comes before a later one that arrived first: the reception
    // times would go back, the delivery times do not.
    const auto add = [this](const auto& s, const dds::SampleMeta&) {
      session_->add(s, realtime_ns());
    };
    switch (id) {
      case TopicId::kGlove: glove_.emplace(participant_, dds::kGlove, add, kWire); break;
      case TopicId::kWrist: wrist_.emplace(participant_, dds::kWrist, add, kWire); break;
      case TopicId::kHandCommand:
        hand_cmd_.emplace(participant_, dds::kHandCommand, add, kWire);
        break;
      case TopicId::kArmCommand:
        arm_cmd_.emplace(participant_, dds::kArmCommand, add, kWire);
        break;
      case TopicId::kHandState:
        hand_state_.emplace(participant_, dds::kHandState, add, kWire);
        break;
      case TopicId::kArmState:
        arm_state_.emplace(participant_, dds::kArmState, add, kWire);
        break;
    }
  }
  void stop_readers() {
    glove_.reset();
    wrist_.reset();
    hand_cmd_.reset();
    arm_cmd_.reset();
    hand_state_.reset();
    arm_state_.reset();
  }
  std::string topic_list() {
    std::string s;
    for (const auto& t : session_->summary()) s += (s.empty() ? "" : ", ") + std::string(session::info(t.id).topic);
    return s;
  }

  RecordConfig config_;
  std::unique_ptr<session::SessionSink> session_;
  // DDS entities last: the readers write into session_ and are destroyed first.
  dds::Participant participant_;
  std::optional<dds::Reader<GloveSamplePubSubType>> glove_;
  std::optional<dds::Reader<WristPosePubSubType>> wrist_;
  std::optional<dds::Reader<HandCommandPubSubType>> hand_cmd_;
  std::optional<dds::Reader<ArmCommandPubSubType>> arm_cmd_;
  std::optional<dds::Reader<HandStatePubSubType>> hand_state_;
  std::optional<dds::Reader<ArmStatePubSubType>> arm_state_;
};

int inspect(const std::string& dir) {
  const std::optional<std::string> mcap = session::mcap_file(dir);
  const session::SessionReport report = mcap ? session::inspect_mcap(*mcap) : session::inspect(dir);
  for (const auto& w : report.warnings) log::warn(w);
  print_summary(report.topics, "session " + dir + " (" + report.status + ")");
  return app::kExitOk;
}

/// Copies an MCAP session, a killed recording's too, into a new indexed file.
int reindex(const std::string& in, const std::string& out) {
  const mcap::ReadReport r =
      mcap::copy(in, out, {std::string("teleop-dds ") + PROJECT_VERSION, "", 1 << 20, true});
  if (r.cut) log::warn(*r.cut);
  std::printf("%s: %llu messages on %zu channels copied into %s, closed and indexed\n", in.c_str(),
              static_cast<unsigned long long>(r.messages), r.channels.size(), out.c_str());
  std::fflush(stdout);
  return app::kExitOk;
}

}  // namespace
}  // namespace teleop::record

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::record;
  CLI::App cli{
      "teleop-record: records teleop/* topics into a session folder (one CSV per topic and a "
      "manifest, docs/session.md), or with --format mcap into one MCAP file for Foxglove "
      "(docs/foxglove.md)"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string out_dir;
  std::string inspect_dir;
  std::vector<std::string> topics;
  std::optional<double> duration;
  std::optional<std::string> format;
  auto* out = cli.add_option("--out", out_dir,
                             "session folder to create (must not exist or be empty); with "
                             "--format mcap: that folder holding session.mcap, or a FILE.mcap "
                             "(must not exist)");
  auto* insp =
      cli.add_option("--inspect", inspect_dir,
                     "check an existing session (a folder or an MCAP file) and print its summary");
  std::string reindex_file;
  auto* reidx =
      cli.add_option(
             "--reindex", reindex_file,
             "copy an MCAP session (a killed recording's too: its whole records) into a new "
             "closed, indexed MCAP file named by --out")
          ->excludes(insp);
  cli.add_option("--format", format,
                 "csv (default: one CSV per topic and a manifest) or mcap (one MCAP file, CDR "
                 "samples with idl/teleop.idl as schemas, for Foxglove)")
      ->check(CLI::IsMember({"csv", "mcap"}))
      ->excludes(insp);
  out->excludes(insp);
  cli.add_option("--topics", topics,
                 "topics to record: all (default), or names such as teleop/hand/command, "
                 "hand/command or hand_command")
      ->delimiter(',');
  cli.add_option("--duration", duration, "stop after S seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  for (const char* o : {"--format", "--topics", "--duration"}) reidx->excludes(cli.get_option(o));
  return app::run(cli, argc, argv, "record", common, [&]() -> int {
    if (!inspect_dir.empty()) {
      try {
        return inspect(inspect_dir);
      } catch (const Error& e) {
        log::error(e.what());
        return app::kExitFailure;
      }
    }
    if (!reindex_file.empty()) {
      if (out_dir.empty())
        throw ConfigError("command line", "--out", "nothing", "the new MCAP file for --reindex");
      try {
        return reindex(reindex_file, out_dir);
      } catch (const Error& e) {
        log::error(e.what());
        return app::kExitFailure;
      }
    }
    if (out_dir.empty()) throw ConfigError("command line", "--out", "nothing", "a session folder (or --inspect DIR)");
    RecordConfig config = load_config(common.config);
    if (!topics.empty()) config.topics = topics;
    if (duration) config.duration_s = *duration;
    if (format) config.format = *format;
    const auto ids = parse_topics(config.topics, common.config.empty() ? "--topics" : common.config);
    RecordComponent recorder(config, ids, out_dir,
                             {common.domain, common.qos, app::instance_name(common, "record")});
    recorder.run();
    return app::kExitOk;
  });
}
