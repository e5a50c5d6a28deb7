// teleop-monitor: subscribes to every teleop/* topic and reports what flowed: samples per
// topic, samples lost (gaps in each publisher's seq), operator-to-robot latency measured from
// origin_stamp_ns, and the servers' status. The demo's summary is its report. The statistics,
// the web view's live state, the trace file and the summary are teleop::monitoring
// (common/monitoring/); this is the flags, the DDS readers feeding them, and the loop.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/config/arm_config.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/kinematics/models.hpp"
#include "teleop/monitoring/live_state.hpp"
#include "teleop/monitoring/stats.hpp"
#include "teleop/monitoring/summary.hpp"
#include "teleop/monitoring/trace.hpp"
#include "teleop/session/session.hpp"
#include "teleop/webview/live.hpp"
#include "teleop/webview/web_server.hpp"

namespace teleop::monitor {
namespace {

using monitoring::ArmTrackingStats;
using monitoring::CommandSourceStats;
using monitoring::HeadsetLatency;
using monitoring::LiveState;
using monitoring::RecognitionStats;
using monitoring::TopicStats;

/// The monitor observes the wire as it is: it never applies a profile's injected delay.
constexpr dds::ReaderOptions kWire{.apply_delay = false};

class MonitorComponent {
 public:
  explicit MonitorComponent(const dds::ParticipantOptions& options)
      : qos_source_(options.qos_file.empty() ? "built-in default.xml" : options.qos_file),
        domain_(options.domain),
        participant_(options),
        glove_(participant_, dds::kGlove,
               [this](const GloveSample& s, const dds::SampleMeta&) {
                 glove_stats_.record(s.header(), std::nullopt, realtime_ns());
                 headset_.on_glove(s.header());
                 recognition_.on_glove(s.header().stamp_ns(), s.performed());
               },
               kWire),
        wrist_(participant_, dds::kWrist,
               [this](const WristPose& s, const dds::SampleMeta&) {
                 wrist_stats_.record(s.header(), std::nullopt, realtime_ns());
                 headset_.on_wrist(s.header());
               },
               kWire),
        hand_cmd_(participant_, dds::kHandCommand,
                  [this](const HandCommand& s, const dds::SampleMeta&) {
                    hand_cmd_stats_.record(s.header(), std::nullopt, realtime_ns());
                    live_.on_hand_command(s);
                    recognition_.on_command(s.header().origin_stamp_ns(), s.grasp_type(), s.mode(),
                                            s.progress());
                  },
                  kWire),
        arm_cmd_(participant_, dds::kArmCommand,
                 [this](const ArmCommand& s, const dds::SampleMeta&) {
                   arm_cmd_stats_.record(s.header(), std::nullopt, realtime_ns());
                 },
                 kWire),
        hand_state_(participant_, dds::kHandState,
                    [this](const HandState& s, const dds::SampleMeta&) {
                      hand_state_stats_.record(s.header(), s.applied_command_seq(), realtime_ns());
                      hand_state_stats_.count_status(session::hand_status_name(s.status()));
                      hand_source_.on_state(s.command_source().to_string(), s.command_writers());
                      live_.on_hand_state(s);
                    },
                    kWire),
        arm_state_(participant_, dds::kArmState,
                   [this](const ArmState& s, const dds::SampleMeta&) {
                     arm_state_stats_.record(s.header(), s.applied_command_seq(), realtime_ns());
                     arm_state_stats_.count_status(session::arm_status_name(s.status()));
                     arm_tracking_.on_state(s);
                     arm_source_.on_state(s.command_source().to_string(), s.command_writers());
                     live_.on_arm_state(s);
                   },
                   kWire) {}
  MonitorComponent(const MonitorComponent&) = delete;
  MonitorComponent& operator=(const MonitorComponent&) = delete;

  /// Runs for `duration_s` (0: until shutdown). With `interval_s` > 0, calls `on_interval`
  /// every interval with what each topic delivered in it (JSON, as the report's topics).
  nlohmann::json run(double duration_s, double interval_s = 0,
                     const std::function<void(const nlohmann::json&)>& on_interval = {}) {
    const std::int64_t start = monotonic_ns();
    // duration_ns clamps (--duration 1e300): start + it cannot overflow.
    const std::int64_t end =
        duration_s > 0 ? start + duration_ns(duration_s) : std::numeric_limits<std::int64_t>::max();
    const std::int64_t interval_ns = duration_ns(interval_s);
    std::int64_t interval_start = start;
    std::int64_t next_interval = interval_ns > 0 && on_interval
                                     ? start + interval_ns
                                     : std::numeric_limits<std::int64_t>::max();
    while (!wait_for_shutdown(std::min<std::int64_t>(
               {kNsPerS, end - monotonic_ns(), next_interval - monotonic_ns()})) &&
           monotonic_ns() < end) {
      recognition_.compact(realtime_ns(), 5 * kNsPerS);
      if (const std::int64_t now = monotonic_ns(); now >= next_interval) {
        const double span = static_cast<double>(now - interval_start) * 1e-9;
        nlohmann::json j;
        j["t_s"] = static_cast<double>(now - start) * 1e-9;
        j["duration_s"] = span;
        j["topics"] = nlohmann::json::array();
        for (TopicStats* t : topics()) j["topics"].push_back(t->take_interval(span));
        j["statistics_bytes"] = statistics_bytes();
        on_interval(j);
        interval_start = now;
        next_interval += interval_ns * (1 + (now - next_interval) / interval_ns);
      }
    }
    const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
    nlohmann::json j;
    j["domain"] = domain_;
    j["qos"] = qos_source_;
    j["secured"] = participant_.secured();
    j["security"] = participant_.security();
    j["duration_s"] = elapsed;
    j["topics"] = nlohmann::json::array();
    for (const TopicStats* t : topics()) j["topics"].push_back(t->report(elapsed));
    j["recognition"] = recognition_.report();
    j["arm"] = arm_tracking_.report();
    // Bounded: the percentiles are estimates, the counts exact (teleop/core/histogram.hpp).
    j["latency_estimate"] = "fixed-bin histogram, percentiles within " +
                            std::to_string(static_cast<int>(monitoring::kLatencyMs.relative_error * 100)) +
                            " % (count, min, max, mean exact)";
    j["statistics_bytes"] = statistics_bytes();
    j["command_sources"] = {{"hand server", hand_source_.report()},
                            {"arm server", arm_source_.report()}};
    // A headset as the glove (docs/xr.md): the latency from its XR frames.
    if (nlohmann::json h = headset_.report(); !h.is_null()) j["headset"] = std::move(h);
    return j;
  }

 /// The web view's snapshot (docs/webview.md) as one JSON line. Called on the web server's
  /// ticker thread only (rate_ is its own); each part under the lock of the statistics it
  /// reads, each held for a copy, never while anything is sent.
  std::string snapshot() {
    const std::int64_t now = realtime_ns();
    const std::int64_t mono = monotonic_ns();
    nlohmann::json j;
    j["time_ns"] = now;
    j["uptime_s"] = static_cast<double>(mono - started_) * 1e-9;
    j["domain"] = domain_;
    j["qos"] = qos_source_;
    j["secured"] = participant_.secured();
    j["security"] = participant_.security();
    j["latency_bin_edges_ms"] = webview::latency_bin_edges_ms();
    j["topics"] = nlohmann::json::array();
    const bool roll = mono - rate_.window_start >= kNsPerS;
    std::size_t i = 0;
    for (const TopicStats* t : topics()) {
      nlohmann::json tj = t->live();
      const auto samples = tj["samples"].get<std::uint64_t>();
      if (roll) {
        rate_.hz[i] = static_cast<double>(samples - rate_.samples[i]) /
                      (static_cast<double>(mono - rate_.window_start) * 1e-9);
        rate_.samples[i] = samples;
      }
      tj["rate_hz"] = rate_.hz[i];  // over the last whole second
      j["topics"].push_back(std::move(tj));
      ++i;
    }
    if (roll) rate_.window_start = mono;
    live_.add_to(j, now);
    j["recognition_modes"] = recognition_.modes();
    j["statistics_bytes"] = statistics_bytes();
    return j.dump();
  }

  /// What --trace writes rows of, and when the monitor started (CLOCK_MONOTONIC ns).
  const LiveState& live() const { return live_; }
  std::int64_t started_ns() const { return started_; }

 private:
  std::array<TopicStats*, 6> topics() {
    return {&glove_stats_,   &wrist_stats_,      &hand_cmd_stats_,
            &arm_cmd_stats_, &hand_state_stats_, &arm_state_stats_};
  }
  /// The bytes the per-topic statistics hold (the same after an hour as after a minute).
  std::size_t statistics_bytes() {
    std::size_t n = 0;
    for (const TopicStats* t : topics()) n += t->memory_bytes();
    return n;
  }

  std::string qos_source_;
  int domain_;
  TopicStats glove_stats_{dds::kGlove.name}, wrist_stats_{dds::kWrist.name},
      hand_cmd_stats_{dds::kHandCommand.name}, arm_cmd_stats_{dds::kArmCommand.name},
      hand_state_stats_{dds::kHandState.name}, arm_state_stats_{dds::kArmState.name};
  RecognitionStats recognition_;
  ArmTrackingStats arm_tracking_;
  HeadsetLatency headset_;
  LiveState live_;
  struct Rates {  // the snapshot's per-topic rates, on the web view's ticker thread only
    std::int64_t window_start = monotonic_ns();
    std::array<std::uint64_t, 6> samples{};
    std::array<double, 6> hz{};
  } rate_;
  std::int64_t started_ = monotonic_ns();
  CommandSourceStats hand_source_, arm_source_;  // on the state readers' threads
  dds::Participant participant_;
  dds::Reader<GloveSamplePubSubType> glove_;
  dds::Reader<WristPosePubSubType> wrist_;
  dds::Reader<HandCommandPubSubType> hand_cmd_;
  dds::Reader<ArmCommandPubSubType> arm_cmd_;
  dds::Reader<HandStatePubSubType> hand_state_;
  dds::Reader<ArmStatePubSubType> arm_state_;
};

}  // namespace
}  // namespace teleop::monitor

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::monitor;
  CLI::App cli{"teleop-monitor: what flowed on every teleop/* topic, and how late"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  double duration = 0.0;
  std::string report_path;
  bool require_flow = false;
  cli.add_option("--duration", duration, "stop after S seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--report", report_path, "write the report as JSON to this file");
  double interval = 0.0;
  std::string interval_path;
  cli.add_option("--interval", interval, "with --interval-report: every S seconds (> 0)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--interval-report", interval_path,
                 "append one JSON line per interval to this file: each topic's samples, lost "
                 "and latency in that interval (deploy/soak.sh reads it)");
  cli.add_flag("--require-flow", require_flow,
               "exit 3 unless every topic delivered samples and both states carried latency");
  int http_port = 0;
  std::string http_bind = "127.0.0.1";
  CLI::Option* http = cli.add_option(
      "--http", http_port,
      "serve the live web view on this TCP port (0: any free one, logged): the page, "
      "/snapshot and /events, read-only (docs/webview.md)")
      ->check(CLI::Range(0, 65535));
  cli.add_option("--http-bind", http_bind,
                 "the address --http listens on (default 127.0.0.1: this host only; the view "
                 "is read-only but shows the rig to whoever reaches it, so bind another "
                 "address only on a trusted network)")
      ->needs(http);
  std::string arm_model = "fr3";
  cli.add_option("--arm-model", arm_model,
                 "the arm the web view draws in 3-D: fr3 (default, as teleop-arm-server), tx90, "
                 "or the arm server's config FILE (config/arm/*.yaml); the page computes the "
                 "arm's forward kinematics from it")
      ->needs(http);
  std::string trace_path;
  cli.add_option("--trace", trace_path,
                 "write a CSV of the hand's joints commanded and measured and the arm's target "
                 "and flange positions, 20 rows a second, at most one hour (deploy/demo.sh "
                 "plots it); written as FILE.partial, renamed at the end");
  return app::run(cli, argc, argv, "monitor", common, [&]() -> int {
    // The monitor has no settings of its own yet: a config file may only be empty.
    if (!common.config.empty()) config::ConfigNode::load_file(common.config).finish();
    // The page's charts are Debian's Chart.js, never fetched from elsewhere: refuse the web
    // view without it, having started nothing.
    if (http->count() > 0 && !std::filesystem::is_regular_file(webview::kDebianChartJs)) {
      throw ConfigError(webview::kDebianChartJs,
                        "missing: --http serves Chart.js from Debian's libjs-chart.js "
                        "(apt-get install libjs-chart.js; deploy/setup.sh installs it)");
    }
    if (http->count() > 0 && !std::filesystem::is_regular_file(webview::kDebianThreeJs)) {
      throw ConfigError(webview::kDebianThreeJs,
                        "missing: --http serves three.js from Debian's libjs-three "
                        "(apt-get install libjs-three; deploy/setup.sh installs it)");
    }
    // The arm the page draws: a built-in model by name, or the arm server's config file
    // (loaded and checked as the arm server loads it).
    std::string model_json = "null";
    if (http->count() > 0) {
      kinematics::ArmModel model;
      std::string source;
      if (arm_model == "fr3") {
        model = kinematics::franka_fr3();
        source = "built-in fr3 (config/arm/fr3.yaml)";
      } else if (arm_model == "tx90") {
        model = kinematics::staubli_tx90();
        source = "built-in tx90 (config/arm/tx90.yaml)";
      } else if (std::filesystem::is_regular_file(arm_model)) {
        model = config::load_arm_server_config(arm_model).arm;
        source = arm_model;
      } else {
        throw ConfigError("command line", "--arm-model", "'" + arm_model + "'",
                          "fr3, tx90 or an arm server config file (config/arm/*.yaml)");
      }
      model_json = webview::arm_model_json(model, source);
    }
    // A trace that cannot be written is refused before anything starts.
    if (!trace_path.empty()) monitoring::TraceWriter::check_writable(trace_path);
    nlohmann::json report;
    {
      MonitorComponent monitor({common.domain, common.qos, app::instance_name(common, "monitor")});
      // Declared after the monitor, so destroyed first: no snapshot of a half-destroyed one.
      std::optional<webview::WebServer> web;
      if (http->count() > 0) {
        web.emplace(
            webview::WebServerOptions{
                .bind = http_bind, .port = http_port, .model_json = model_json},
            [&monitor] { return monitor.snapshot(); });
        log::info("web view on http://", http_bind, ":", web->port(), "/ (read-only)");
      }
      std::ofstream lines;
      if (!interval_path.empty()) {
        if (interval <= 0) throw ConfigError("--interval-report", "--interval", "none", "S > 0");
        lines.open(interval_path, std::ios::app);
        if (!lines) throw ConfigError(interval_path, "cannot open it for appending");
      }
      std::optional<monitoring::TraceWriter> trace;
      if (!trace_path.empty()) trace.emplace(trace_path, monitor.live(), monitor.started_ns());
      report = monitor.run(duration, interval_path.empty() ? 0.0 : interval,
                           [&](const nlohmann::json& j) { lines << j.dump() << std::endl; });
      if (trace) trace->finish();
    }
    std::fputs(monitoring::summary_text(report).c_str(), stdout);
    std::fflush(stdout);
    std::fputs(monitoring::command_sources_text(report).c_str(), stdout);
    if (!report_path.empty()) {
      try {
        write_file_atomic(report_path, report.dump(2) + "\n");
      } catch (const Error& e) {
        log::error("cannot write the report: ", e.what());
        return app::kExitFailure;
      }
    }
    if (require_flow) {
      if (const auto topic = monitoring::topic_without_flow(report)) {
        log::error("no samples with latency on ", *topic);
        return 3;
      }
    }
    return app::kExitOk;
  });
}
