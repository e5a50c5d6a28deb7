#include "teleop/mapping/joint_space.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace teleop::mapping {

double saturate(double x) { return std::clamp(x, 0.0, 1.0); }

double normalise(double raw, const Range& calibration) {
  return saturate((raw - calibration.min) / (calibration.max - calibration.min));
}

double scale(double y, const Range& joint_range) {
  return joint_range.min + y * (joint_range.max - joint_range.min);
}

std::optional<NormalisedGlove> normalise_glove(std::span<const double> raw,
                                               const JointSpaceConfig& config,
                                               const AbsentChannels& absent) {
  const GloveLayout& l = config.layout;
  if (raw.size() != l.channel_count || config.channel_ranges.size() != l.channel_count) {
    return std::nullopt;
  }
  const std::array<std::size_t, 4> distal{l.thumb_distal, l.index_distal, l.middle_distal,
                                          l.ring_distal};
  const auto is_absent = [&](std::size_t channel) {
    return channel < absent.size() && absent.test(channel);
  };
  for (std::size_t channel : l.channels()) {
    if (channel >= raw.size()) return std::nullopt;
    if (is_absent(channel)) {
      // Only a distal sensor has a stand-in (its finger's medium one).
      if (std::find(distal.begin(), distal.end(), channel) == distal.end()) return std::nullopt;
      continue;
    }
    if (!std::isfinite(raw[channel])) return std::nullopt;
  }
  const auto n = [&](std::size_t channel) {
    return normalise(raw[channel], config.channel_ranges[channel]);
  };
  // A distal sensor the glove does not have (the 18-sensor CyberGlove has no DIP sensors,
  // docs/cyberglove.md; its model says so) reads as its finger's medium sensor, the coupling
  // the hand's own distal joints have.
  // A medium channel is never absent here: the check above refused that sample.
  const auto distal_of = [&](std::size_t d, std::size_t m) { return is_absent(d) ? n(m) : n(d); };
  return NormalisedGlove{
      n(l.thumb_base),     n(l.thumb_index_abduction), n(l.thumb_medium),
      distal_of(l.thumb_distal, l.thumb_medium), n(l.index_proximal), n(l.index_medium),
      distal_of(l.index_distal, l.index_medium), n(l.index_middle_abduction), n(l.middle_proximal),
      n(l.middle_medium),  distal_of(l.middle_distal, l.middle_medium), n(l.middle_ring_abduction),
      n(l.ring_proximal),  n(l.ring_medium),           distal_of(l.ring_distal, l.ring_medium)};
}

void flexion_mapping(const NormalisedGlove& g, const JointSpaceConfig& c, SahJoints& out) {
  const auto& r = c.joint_ranges;
  out[kIndexProximal] = scale(g.index_proximal, r[kIndexProximal]);
  out[kIndexMedium] = scale((g.index_medium + g.index_distal) / 2.0, r[kIndexMedium]);
  out[kMiddleProximal] = scale(g.middle_proximal, r[kMiddleProximal]);
  out[kMiddleMedium] = scale((g.middle_medium + g.middle_distal) / 2.0, r[kMiddleMedium]);
  out[kRingProximal] = scale(g.ring_proximal, r[kRingProximal]);
  out[kRingMedium] = scale((g.ring_medium + g.ring_distal) / 2.0, r[kRingMedium]);
}

void abduction_mapping(const NormalisedGlove& g, const JointSpaceConfig& c, SahJoints& out) {
  const auto& r = c.joint_ranges;
  const double theta1 = g.index_middle_abduction;
  const double theta2 = g.middle_ring_abduction;
  double omega_i = theta1;
  const double omega_m = 0.5 + (theta2 - theta1) / 2.0;
  double omega_r = 1.0 - theta2;
  // µ is configured in degrees and applied in the middle joint's normalised units (pinned).
  const double middle_span_deg =
      (r[kMiddleAbduction].max - r[kMiddleAbduction].min) * 180.0 / std::numbers::pi;
  const double mu = c.mu_deg / middle_span_deg;
  if (omega_i < omega_m + mu) omega_i = omega_m + mu;
  if (omega_r > omega_m - mu) omega_r = omega_m - mu;
  // Joint limits win over finger separation (pinned).
  out[kIndexAbduction] = scale(saturate(omega_i), r[kIndexAbduction]);
  out[kMiddleAbduction] = scale(saturate(omega_m), r[kMiddleAbduction]);
  out[kRingAbduction] = scale(saturate(omega_r), r[kRingAbduction]);
}

void thumb_flexion_mapping(const NormalisedGlove& g, const JointSpaceConfig& c, SahJoints& out) {
  const auto& r = c.joint_ranges;
  out[kThumbProximal] = scale(g.thumb_index_abduction, r[kThumbProximal]);
  out[kThumbMedium] = scale((g.thumb_medium + g.thumb_distal) / 2.0, r[kThumbMedium]);
}

void thumb_base_abduction_mapping(const NormalisedGlove& g, const JointSpaceConfig& c,
                                  SahJoints& out) {
  const auto& r = c.joint_ranges;
  const double t = g.thumb_base;
  out[kThumbBase] = t < 0.5 ? r[kThumbBase].min : scale((t - 0.5) / 0.5, r[kThumbBase]);
  out[kThumbAbduction] = scale(t, r[kThumbAbduction]);
}

SahJoints joint_space_mapping(const NormalisedGlove& g, const JointSpaceConfig& config) {
  SahJoints out{};
  flexion_mapping(g, config, out);
  abduction_mapping(g, config, out);
  thumb_flexion_mapping(g, config, out);
  thumb_base_abduction_mapping(g, config, out);
  return out;
}

std::optional<SahJoints> joint_space_mapping(std::span<const double> raw,
                                             const JointSpaceConfig& config,
                                             const AbsentChannels& absent) {
  const std::optional<NormalisedGlove> g = normalise_glove(raw, config, absent);
  if (!g) return std::nullopt;
  return joint_space_mapping(*g, config);
}

}  // namespace teleop::mapping
