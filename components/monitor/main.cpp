// teleop-monitor: subscribes to every teleop/* topic and reports what flowed: samples per
// topic, samples lost (gaps in each publisher's seq), operator-to-robot latency measured from
// origin_stamp_ns, and the servers' status. The demo's summary is its report.
//
// Latency of a state topic counts each applied command once, at the first state that carries
// it: later states repeat the same origin and would only add the time since.

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/config/config_node.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/stats.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::monitor {
namespace {

/// What one topic delivered. Thread-safe: each reader's callback locks it.
class TopicStats {
 public:
  explicit TopicStats(std::string name) : name_(std::move(name)) {}

  /// Records a sample's header; `latency_key` is the applied command for state topics
  /// (count latency once per key) or nullopt to count every sample.
  void record(const Header& h, std::optional<std::uint64_t> latency_key) {
    const std::int64_t now = realtime_ns();
    const std::lock_guard lock(mutex_);
    ++samples_;
    auto [it, first] = last_seq_.try_emplace(h.source().to_string(), h.seq());
    if (!first) {
      if (h.seq() > it->second + 1) lost_ += h.seq() - it->second - 1;
      if (h.seq() <= it->second) ++out_of_order_;
      it->second = std::max(it->second, h.seq());
    }
    if (h.origin_stamp_ns() == 0) return;  // nothing applied yet
    if (latency_key && !latency_keys_[h.source().to_string()].insert(*latency_key).second) return;
    latency_ms_.add(static_cast<double>(now - h.origin_stamp_ns()) * 1e-6);
  }

  void count_status(const std::string& status) {
    const std::lock_guard lock(mutex_);
    ++statuses_[status];
  }

  nlohmann::json report(double duration_s) const {
    const std::lock_guard lock(mutex_);
    nlohmann::json j;
    j["topic"] = name_;
    j["samples"] = samples_;
    j["lost"] = lost_;
    j["out_of_order"] = out_of_order_;
    j["publishers"] = last_seq_.size();
    j["rate_hz"] = duration_s > 0 ? static_cast<double>(samples_) / duration_s : 0.0;
    j["latency_ms"] = {{"count", latency_ms_.count()},
                       {"p50", latency_ms_.percentile(50)},
                       {"p99", latency_ms_.percentile(99)},
                       {"max", latency_ms_.max()}};
    if (!statuses_.empty()) j["status"] = statuses_;
    return j;
  }

 private:
  std::string name_;
  mutable std::mutex mutex_;
  std::uint64_t samples_ = 0, lost_ = 0, out_of_order_ = 0;
  std::map<std::string, std::uint64_t> last_seq_;
  std::map<std::string, std::set<std::uint64_t>> latency_keys_;
  std::map<std::string, std::uint64_t> statuses_;
  Series latency_ms_;
};

const char* hand_status_name(HandStatus s) {
  switch (s) {
    case HAND_NO_COMMAND: return "NO_COMMAND";
    case HAND_OK: return "OK";
    case HAND_STALE_COMMAND: return "STALE_COMMAND";
    case HAND_SAFE_POSE: return "SAFE_POSE";
    case HAND_FAULT: return "FAULT";
    case HAND_BUS_OFF: return "BUS_OFF";
  }
  return "UNKNOWN";
}

const char* arm_status_name(ArmStatus s) {
  switch (s) {
    case ARM_NO_COMMAND: return "NO_COMMAND";
    case ARM_TRACKING: return "TRACKING";
    case ARM_HOLDING: return "HOLDING";
    case ARM_STALE_COMMAND: return "STALE_COMMAND";
    case ARM_FAULT: return "FAULT";
  }
  return "UNKNOWN";
}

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
                 glove_stats_.record(s.header(), std::nullopt);
               },
               kWire),
        wrist_(participant_, dds::kWrist,
               [this](const WristPose& s, const dds::SampleMeta&) {
                 wrist_stats_.record(s.header(), std::nullopt);
               },
               kWire),
        hand_cmd_(participant_, dds::kHandCommand,
                  [this](const HandCommand& s, const dds::SampleMeta&) {
                    hand_cmd_stats_.record(s.header(), std::nullopt);
                  },
                  kWire),
        arm_cmd_(participant_, dds::kArmCommand,
                 [this](const ArmCommand& s, const dds::SampleMeta&) {
                   arm_cmd_stats_.record(s.header(), std::nullopt);
                 },
                 kWire),
        hand_state_(participant_, dds::kHandState,
                    [this](const HandState& s, const dds::SampleMeta&) {
                      hand_state_stats_.record(s.header(), s.applied_command_seq());
                      hand_state_stats_.count_status(hand_status_name(s.status()));
                    },
                    kWire),
        arm_state_(participant_, dds::kArmState,
                   [this](const ArmState& s, const dds::SampleMeta&) {
                     arm_state_stats_.record(s.header(), s.applied_command_seq());
                     arm_state_stats_.count_status(arm_status_name(s.status()));
                   },
                   kWire) {}
  MonitorComponent(const MonitorComponent&) = delete;
  MonitorComponent& operator=(const MonitorComponent&) = delete;

  nlohmann::json run(double duration_s) {
    const std::int64_t start = monotonic_ns();
    if (duration_s > 0) {
      wait_for_shutdown(static_cast<std::int64_t>(duration_s * 1e9));
    } else {
      while (!wait_for_shutdown(kNsPerS)) {
      }
    }
    const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
    nlohmann::json j;
    j["domain"] = domain_;
    j["qos"] = qos_source_;
    j["duration_s"] = elapsed;
    j["topics"] = nlohmann::json::array(
        {glove_stats_.report(elapsed), wrist_stats_.report(elapsed),
         hand_cmd_stats_.report(elapsed), arm_cmd_stats_.report(elapsed),
         hand_state_stats_.report(elapsed), arm_state_stats_.report(elapsed)});
    return j;
  }

 private:
  std::string qos_source_;
  int domain_;
  TopicStats glove_stats_{dds::kGlove.name}, wrist_stats_{dds::kWrist.name},
      hand_cmd_stats_{dds::kHandCommand.name}, arm_cmd_stats_{dds::kArmCommand.name},
      hand_state_stats_{dds::kHandState.name}, arm_state_stats_{dds::kArmState.name};
  dds::Participant participant_;
  dds::Reader<GloveSamplePubSubType> glove_;
  dds::Reader<WristPosePubSubType> wrist_;
  dds::Reader<HandCommandPubSubType> hand_cmd_;
  dds::Reader<ArmCommandPubSubType> arm_cmd_;
  dds::Reader<HandStatePubSubType> hand_state_;
  dds::Reader<ArmStatePubSubType> arm_state_;
};

void print_summary(const nlohmann::json& r) {
  std::printf("\n=== teleop-dds summary: domain %d, %.1f s, QoS %s ===\n",
              r["domain"].get<int>(), r["duration_s"].get<double>(),
              r["qos"].get<std::string>().c_str());
  std::printf("%-22s %9s %6s %9s   %s\n", "topic", "samples", "lost", "rate Hz",
              "latency from operator sample: p50 / p99 / max ms");
  for (const auto& t : r["topics"]) {
    const auto& l = t["latency_ms"];
    std::printf("%-22s %9llu %6llu %9.1f   ", t["topic"].get<std::string>().c_str(),
                t["samples"].get<unsigned long long>(), t["lost"].get<unsigned long long>(),
                t["rate_hz"].get<double>());
    if (l["count"].get<std::size_t>() > 0 && t["topic"] != dds::kGlove.name &&
        t["topic"] != dds::kWrist.name) {
      std::printf("%.3f / %.3f / %.3f (n=%zu)", l["p50"].get<double>(), l["p99"].get<double>(),
                  l["max"].get<double>(), l["count"].get<std::size_t>());
    } else {
      std::printf("-");
    }
    std::printf("\n");
  }
  for (const auto& t : r["topics"]) {
    if (!t.contains("status")) continue;
    std::printf("%s status:", t["topic"].get<std::string>().c_str());
    for (const auto& [name, count] : t["status"].items()) {
      std::printf(" %s %llu", name.c_str(), count.get<unsigned long long>());
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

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
  cli.add_flag("--require-flow", require_flow,
               "exit 3 unless every topic delivered samples and both states carried latency");
  return app::run(cli, argc, argv, "monitor", common, [&]() -> int {
    // The monitor has no settings of its own yet: a config file may only be empty.
    if (!common.config.empty()) config::ConfigNode::load_file(common.config).finish();
    nlohmann::json report;
    {
      MonitorComponent monitor({common.domain, common.qos, app::instance_name(common, "monitor")});
      report = monitor.run(duration);
    }
    print_summary(report);
    if (!report_path.empty()) {
      const std::string tmp = report_path + ".tmp";
      std::ofstream(tmp) << report.dump(2) << "\n";
      if (std::rename(tmp.c_str(), report_path.c_str()) != 0) {
        log::error("cannot write the report to ", report_path);
        return app::kExitFailure;
      }
    }
    if (require_flow) {
      for (const auto& t : report["topics"]) {
        const bool state = t["topic"] == teleop::dds::kHandState.name ||
                           t["topic"] == teleop::dds::kArmState.name;
        if (t["samples"].get<std::uint64_t>() == 0 ||
            (state && t["latency_ms"]["count"].get<std::size_t>() == 0)) {
          log::error("no samples with latency on ", t["topic"].get<std::string>());
          return 3;
        }
      }
    }
    return app::kExitOk;
  });
}
