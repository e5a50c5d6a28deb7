#include "teleop/gloves/glove_model.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace teleop::gloves {
namespace {

constexpr GloveModelSpec kRaw22{"cyberglove_raw22", 22, 1.0, 255.0, "a raw count 1..255"};
constexpr GloveModelSpec kAngles20{"joint_angles20", 20, -2.0 * std::numbers::pi,
                                   2.0 * std::numbers::pi, "an angle in rad, |v| <= 2 pi"};
constexpr GloveModelSpec kRaw18{"cyberglove_raw18", 18, 1.0, 255.0, "a raw count 1..255"};

std::string text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

const GloveModelSpec& glove_model(GloveKind kind) {
  switch (kind) {
    case GloveKind::kJointAngles20:
      return kAngles20;
    case GloveKind::kCyberGloveRaw18:
      return kRaw18;
    case GloveKind::kCyberGloveRaw22:
      break;
  }
  return kRaw22;
}

std::optional<GloveKind> glove_kind_from_name(std::string_view name) {
  for (const GloveKind k :
       {GloveKind::kCyberGloveRaw22, GloveKind::kJointAngles20, GloveKind::kCyberGloveRaw18}) {
    if (name == glove_model(k).name) return k;
  }
  return std::nullopt;
}

std::string check_glove_values(GloveKind kind, std::span<const double> values) {
  const GloveModelSpec& m = glove_model(kind);
  if (values.size() != m.count) {
    return std::to_string(values.size()) + " values (expected " + std::to_string(m.count) +
           " for " + m.name + ")";
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    // Written so that NaN fails: every comparison with it is false.
    if (!(v >= m.min && v <= m.max)) {
      return "value " + std::to_string(i) + " is " + text(v) + " (expected " + m.expected + ")";
    }
  }
  return {};
}

}  // namespace teleop::gloves
