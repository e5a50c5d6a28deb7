#include "teleop/dds/delay.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "teleop/core/error.hpp"
#include "teleop/dds/delay_line.hpp"

namespace teleop::dds {

namespace {
constexpr const char* kPrefix = "teleop.delay.";

double parse_number(const std::string& where, const std::string& name, const std::string& value,
                    double lo, double hi, const std::string& expected) {
  double v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size() || !std::isfinite(v) || v < lo ||
      v > hi) {
    throw ConfigError(where, "property " + name, "'" + value + "'", expected);
  }
  return v;
}
}  // namespace

std::string DelayPolicy::describe() const {
  std::string s = "delay " + std::to_string(static_cast<double>(delay_ns) * 1e-6) + " ms";
  if (jitter_ns > 0) s += " + jitter " + std::to_string(static_cast<double>(jitter_ns) * 1e-6) + " ms";
  if (drop_ratio > 0) s += ", drop " + std::to_string(drop_ratio);
  s += reference == Reference::kSource ? " (from source timestamps)" : " (from reception)";
  return s;
}

DelayPolicy parse_delay_policy(const eprosima::fastrtps::rtps::PropertyPolicy& properties,
                               const std::string& where) {
  DelayPolicy p;
  for (const auto& prop : properties.properties()) {
    const std::string& name = prop.name();
    if (name.rfind("teleop.", 0) != 0) continue;  // someone else's property
    const std::string& value = prop.value();
    if (name == "teleop.delay.ms") {
      p.delay_ns = std::llround(
          parse_number(where, name, value, 0.0, 600'000.0, "a delay in ms in [0, 600000]") * 1e6);
    } else if (name == "teleop.delay.jitter_ms") {
      p.jitter_ns = std::llround(
          parse_number(where, name, value, 0.0, 60'000.0, "a jitter in ms in [0, 60000]") * 1e6);
    } else if (name == "teleop.delay.drop_ratio") {
      p.drop_ratio = parse_number(where, name, value, 0.0, 1.0, "a ratio in [0, 1]");
    } else if (name == "teleop.delay.seed") {
      p.seed = static_cast<std::uint64_t>(
          parse_number(where, name, value, 0.0, 1e15, "a non-negative integer"));
    } else if (name == "teleop.delay.reference") {
      if (value == "source") {
        p.reference = DelayPolicy::Reference::kSource;
      } else if (value == "reception") {
        p.reference = DelayPolicy::Reference::kReception;
      } else {
        throw ConfigError(where, "property " + name, "'" + value + "'", "source or reception");
      }
    } else {
      throw ConfigError(where, "property " + name, "an unknown teleop property",
                        std::string("one of ") + kPrefix +
                            "{ms, jitter_ms, drop_ratio, reference, seed}");
    }
  }
  return p;
}

std::string describe(const DelayStats& s) {
  char buf[260];
  std::snprintf(buf, sizeof buf,
                "released %llu, dropped %llu, overflow %llu; delay error mean %.3f ms, p99 %.3f "
                "ms, max %.3f ms (p99 from a fixed-bin histogram, within %g %%; %s)",
                static_cast<unsigned long long>(s.released),
                static_cast<unsigned long long>(s.dropped),
                static_cast<unsigned long long>(s.overflow), s.error_mean_ms, s.error_p99_ms,
                s.error_max_ms, 100.0 * s.error_relative_bound,
                s.realtime ? "SCHED_FIFO release thread" : "SCHED_OTHER release thread");
  return buf;
}

DelaySchedule::DelaySchedule(const DelayPolicy& policy) : policy_(policy), rng_(policy.seed) {}

std::optional<std::int64_t> DelaySchedule::admit(std::int64_t source_ns, std::int64_t reception_ns) {
  // Both draws happen for every sample, so a sample's fate does not depend on the others'.
  const double drop_draw = unit_(rng_);
  const double jitter_draw = unit_(rng_);
  if (drop_draw < policy_.drop_ratio) {
    ++dropped_;
    return std::nullopt;
  }
  const std::int64_t reference =
      policy_.reference == DelayPolicy::Reference::kSource ? source_ns : reception_ns;
  const auto jitter = static_cast<std::int64_t>(jitter_draw * static_cast<double>(policy_.jitter_ns));
  const std::int64_t due = std::max(reference + policy_.delay_ns + jitter, last_due_ns_);
  last_due_ns_ = due;
  return due;
}

}  // namespace teleop::dds
