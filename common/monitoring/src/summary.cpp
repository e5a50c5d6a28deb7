#include "teleop/monitoring/summary.hpp"

#include <array>
#include <cstdarg>
#include <cstdint>
#include <cstdio>

#include "teleop/dds/topics.hpp"
#include "teleop/monitoring/stats.hpp"

namespace teleop::monitoring {
namespace {

constexpr const char* kGlove = dds::kGlove.name;
constexpr const char* kWrist = dds::kWrist.name;
constexpr const char* kHandState = dds::kHandState.name;
constexpr const char* kArmState = dds::kArmState.name;

/// printf into `out`.
[[gnu::format(printf, 2, 3)]] void put(std::string& out, const char* format, ...) {
  std::va_list args;
  va_start(args, format);
  std::va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (n > 0) {
    const std::size_t at = out.size();
    out.resize(at + static_cast<std::size_t>(n) + 1);
    std::vsnprintf(out.data() + at, static_cast<std::size_t>(n) + 1, format, again);
    out.resize(at + static_cast<std::size_t>(n));
  }
  va_end(again);
}

void headset_lines(std::string& out, const nlohmann::json& r) {
  if (!r.contains("headset") || r["headset"].is_null()) return;
  const auto& h = r["headset"];
  const auto& g = h["frame_to_glove_ms"];
  put(out, "latency from the headset's XR frames (%s, docs/xr.md): -> %s stamp ",
      h["source"].get<std::string>().c_str(), kGlove);
  if (g["count"].get<std::size_t>() > 0) {
    put(out, "p50 %.3f / p99 %.3f ms (n=%zu)", g["p50"].get<double>(), g["p99"].get<double>(),
        g["count"].get<std::size_t>());
  } else {
    put(out, "-");
  }
  put(out, "; -> %s received ", kHandState);
  bool state = false;
  for (const auto& t : r["topics"]) {
    if (t["topic"] != kHandState) continue;
    const auto& l = t["latency_ms"];
    if (l["count"].get<std::size_t>() == 0) break;
    put(out, "p50 %.3f / p99 %.3f ms (n=%zu)", l["p50"].get<double>(), l["p99"].get<double>(),
        l["count"].get<std::size_t>());
    state = true;
  }
  if (!state) put(out, "-");
  put(out, "\n");
}

}  // namespace

std::string summary_text(const nlohmann::json& r) {
  std::string out;
  put(out, "\n=== teleop-dds summary: domain %d, %.1f s, QoS %s ===\n", r["domain"].get<int>(),
      r["duration_s"].get<double>(), r["qos"].get<std::string>().c_str());
  // Fast DDS 2.9 drops an unauthenticated peer silently: say what this run was.
  put(out, "secured: %s (%s)\n", r["secured"].get<bool>() ? "true" : "false",
      r["security"].get<std::string>().c_str());
  put(out, "%-22s %9s %6s %9s   %s\n", "topic", "samples", "lost", "rate Hz",
      "latency from operator sample: p50 / p99 / max ms");
  for (const auto& t : r["topics"]) {
    const auto& l = t["latency_ms"];
    put(out, "%-22s %9llu %6llu %9.1f   ", t["topic"].get<std::string>().c_str(),
        t["samples"].get<unsigned long long>(), t["lost"].get<unsigned long long>(),
        t["rate_hz"].get<double>());
    if (l["count"].get<std::size_t>() > 0 && t["topic"] != kGlove && t["topic"] != kWrist) {
      put(out, "%.3f / %.3f / %.3f (n=%zu)", l["p50"].get<double>(), l["p99"].get<double>(),
          l["max"].get<double>(), l["count"].get<std::size_t>());
    } else {
      put(out, "-");
    }
    put(out, "\n");
  }
  put(out, "latency percentiles: %s\n", r["latency_estimate"].get<std::string>().c_str());
  headset_lines(out, r);
  for (const auto& t : r["topics"]) {
    if (!t.contains("status")) continue;
    put(out, "%s status:", t["topic"].get<std::string>().c_str());
    for (const auto& [name, count] : t["status"].items()) {
      put(out, " %s %llu", name.c_str(), count.get<unsigned long long>());
    }
    put(out, "\n");
  }
  const auto& arm = r["arm"];
  const auto& ep = arm["tracking_error_mm"];
  const auto& eo = arm["tracking_error_deg"];
  if (ep["count"].get<std::size_t>() > 0) {
    put(out,
        "arm tracking error (target vs ee_pose, TRACKING states, n=%zu): position "
        "%.2f / %.2f / %.2f mm, orientation %.3f / %.3f / %.3f deg (p50 / p99 / max); "
        "min manipulability %.4f\n",
        ep["count"].get<std::size_t>(), ep["p50"].get<double>(), ep["p99"].get<double>(),
        ep["max"].get<double>(), eo["p50"].get<double>(), eo["p99"].get<double>(),
        eo["max"].get<double>(), arm["min_manipulability"].get<double>());
  }
  const auto& ev = arm["events"];
  put(out,
      "arm events: %llu refused commands, %llu joint limit, %llu velocity limit, %llu "
      "singularity\n",
      ev["refused_commands"].get<unsigned long long>(), ev["joint_limit"].get<unsigned long long>(),
      ev["velocity_limit"].get<unsigned long long>(), ev["singularity"].get<unsigned long long>());
  const auto& rec = r["recognition"];
  std::uint64_t total = 0;
  for (const auto& [mode, count] : rec["modes"].items()) total += count.get<std::uint64_t>();
  if (total > 0) {
    put(out, "hand commands by mode:");
    for (const auto& [mode, count] : rec["modes"].items()) {
      put(out, " %s %.1f %%", mode.c_str(),
          100.0 * static_cast<double>(count.get<std::uint64_t>()) / static_cast<double>(total));
    }
    put(out, "\n");
  }
  if (rec.contains("confusion")) {
    // Paper 2's gesture mapping: GT is the gesture id (1 power, 2 semi-power, 3 precision).
    const bool gestures = rec["modes"].contains("gesture");
    const std::size_t classes = gestures ? 4 : 10;
    const int width = gestures ? 10 : 7;
    const int label = gestures ? 10 : 8;
    if (gestures) {
      std::uint64_t all = 0;
      std::array<std::uint64_t, 4> recognised{};
      for (std::size_t p = 0; p < 10; ++p) {
        for (std::size_t g = 1; g < 4; ++g) {
          recognised[g] += rec["confusion"][p][g].get<std::uint64_t>();
          all += rec["confusion"][p][g].get<std::uint64_t>();
        }
      }
      put(out, "gestures recognised:");
      for (std::size_t g = 1; g < 4 && all > 0; ++g) {
        put(out, " %s %.1f %%", class_name(true, static_cast<int>(g)).c_str(),
            100.0 * static_cast<double>(recognised[g]) / static_cast<double>(all));
      }
      put(out, "\n");
    }
    if (rec.contains("progress")) {
      const auto& p = rec["progress"];
      put(out,
          "gesture progress p (hand commands): mean %.2f, max %.2f, %.1f %% closed "
          "(p >= 0.99), n=%llu\n",
          p["mean"].get<double>(), p["max"].get<double>(), 100.0 * p["closed_share"].get<double>(),
          p["count"].get<unsigned long long>());
    }
    put(out, "performed (rows) vs recognised %s (columns), samples:\n%-*s",
        gestures ? "gesture" : "GT", label, "");
    for (std::size_t g = 0; g < classes; ++g) {
      put(out, " %*s", width, class_name(gestures, static_cast<int>(g)).c_str());
    }
    put(out, "\n");
    for (std::size_t p = 0; p < classes; ++p) {
      std::uint64_t row_total = 0;
      for (std::size_t g = 0; g < 10; ++g) row_total += rec["confusion"][p][g].get<std::uint64_t>();
      if (row_total == 0) continue;
      put(out, "%-*s", label, class_name(gestures, static_cast<int>(p)).c_str());
      for (std::size_t g = 0; g < classes; ++g) {
        put(out, " %*llu", width, rec["confusion"][p][g].get<unsigned long long>());
      }
      put(out, "\n");
    }
  }
  return out;
}

std::string command_sources_text(const nlohmann::json& r) {
  std::string out;
  if (!r.contains("command_sources")) return out;
  for (const auto& [server, c] : r["command_sources"].items()) {
    put(out, "%s command source:", server.c_str());
    if (c["sources"].empty()) put(out, " none applied");
    for (const auto& s : c["sources"]) {
      put(out, " %s (%llu states)", s["source"].get<std::string>().c_str(),
          s["states"].get<unsigned long long>());
    }
    const auto writers = c["max_command_writers"].get<unsigned>();
    put(out, "; %llu changes; other command writers: %s\n",
        c["changes"].get<unsigned long long>(),
        writers > 1 ? (std::to_string(writers - 1) + " seen and ignored").c_str() : "none");
  }
  return out;
}

std::optional<std::string> topic_without_flow(const nlohmann::json& r) {
  for (const auto& t : r["topics"]) {
    const bool state = t["topic"] == kHandState || t["topic"] == kArmState;
    if (t["samples"].get<std::uint64_t>() == 0 ||
        (state && t["latency_ms"]["count"].get<std::size_t>() == 0)) {
      return t["topic"].get<std::string>();
    }
  }
  return std::nullopt;
}

}  // namespace teleop::monitoring
