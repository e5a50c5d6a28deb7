#pragma once
// teleop-monitor's summary (the demo's, printed at exit) from its report, the JSON that
// --report writes (docs/webview.md, "The monitor's report"). Pure: a report in, text out.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace teleop::monitoring {

/// The summary: the run, each topic's samples, losses, rate and latency from the operator
/// sample (p50 / p99 / max), the servers' statuses, the arm's tracking error and events,
/// the hand commands by mode, paper 2's gestures and progress, the confusion of performed
/// and recognised classes; with a headset as the glove (report "headset"), the latency from
/// its XR frames to the teleop/glove stamp and to the hand state (p50 / p99).
/// @throws nlohmann::json::exception on a report without the keys MonitorReport writes.
std::string summary_text(const nlohmann::json& report);

/// One line per server of report["command_sources"]: the sources it obeyed and how long,
/// how often the source changed, the other command writers seen; "" without that key.
std::string command_sources_text(const nlohmann::json& report);

/// --require-flow: the first topic that delivered no sample, or a state topic
/// (teleop/hand/state, teleop/arm/state) whose samples carried no latency; nullopt when
/// every topic flowed.
std::optional<std::string> topic_without_flow(const nlohmann::json& report);

}  // namespace teleop::monitoring
