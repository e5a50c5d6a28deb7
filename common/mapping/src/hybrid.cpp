#include "teleop/mapping/hybrid.hpp"

#include <algorithm>
#include <cstdint>

namespace teleop::mapping {
namespace {

constexpr double kSPerNs = 1e-9;

/// Seconds from `from_ns` to `to_ns`, 0 when `to_ns` is not later. The difference is taken in
/// unsigned arithmetic: stamps come from input files and the network, and the difference of two
/// arbitrary int64 stamps can overflow int64.
double elapsed_s(std::int64_t from_ns, std::int64_t to_ns) {
  if (to_ns <= from_ns) return 0.0;
  return static_cast<double>(static_cast<std::uint64_t>(to_ns) -
                             static_cast<std::uint64_t>(from_ns)) *
         kSPerNs;
}

}  // namespace

std::string_view mapping_kind_name(MappingKind k) {
  switch (k) {
    case MappingKind::kJoint:
      return "joint";
    case MappingKind::kFuzzy:
      return "fuzzy";
    case MappingKind::kHybrid:
      return "hybrid";
  }
  return "?";
}

std::optional<MappingKind> mapping_kind_from_name(std::string_view name) {
  for (MappingKind k : {MappingKind::kJoint, MappingKind::kFuzzy, MappingKind::kHybrid}) {
    if (mapping_kind_name(k) == name) return k;
  }
  return std::nullopt;
}

std::string_view switch_mode_name(SwitchMode m) {
  return m == SwitchMode::kStateless ? "stateless" : "latched";
}

std::optional<SwitchMode> switch_mode_from_name(std::string_view name) {
  if (name == "stateless") return SwitchMode::kStateless;
  if (name == "latched") return SwitchMode::kLatched;
  return std::nullopt;
}

std::string_view output_mode_name(OutputMode m) {
  return m == OutputMode::kJoint ? "joint" : "pose";
}

HybridMapping::HybridMapping(MappingKind kind, const JointSpaceConfig& joint_space,
                             const FuzzyConfig& fuzzy, const PoseConfig& poses,
                             const HybridConfig& hybrid)
    : kind_(kind), joint_space_(joint_space), fuzzy_(fuzzy), poses_(poses), hybrid_(hybrid) {}

void HybridMapping::reset() {
  latched_ = GraspType::kNone;
  candidate_ = GraspType::kNone;
  candidate_count_ = 0;
  held_.reset();
  has_last_ = false;
  blending_ = false;
}

std::optional<MappingResult> HybridMapping::step(std::span<const double> raw,
                                                 std::int64_t stamp_ns,
                                                 const AbsentChannels& absent) {
  const std::optional<NormalisedGlove> g = normalise_glove(raw, joint_space_, absent);
  if (!g) return std::nullopt;
  MappingResult r = select(*g);
  shape_output(r, stamp_ns);
  return r;
}

MappingResult HybridMapping::select(const NormalisedGlove& g) {
  MappingResult r;
  if (kind_ == MappingKind::kJoint) {
    r.joints = joint_space_mapping(g, joint_space_);
    return r;
  }
  const Recognition rec = recognise(g, fuzzy_);
  r.alpha = rec.alpha;
  r.recognised = rec.gt;

  if (kind_ == MappingKind::kFuzzy) {
    r.mode = OutputMode::kPose;
    if (rec.gt != GraspType::kNone) {
      r.gt = rec.gt;
      r.progress = grasp_progress(g, rec.gt);
      r.joints = pose_mapping(rec.gt, r.progress, poses_);
      held_ = r;
    } else if (held_) {
      r.gt = held_->gt;
      r.progress = held_->progress;
      r.joints = held_->joints;
    } else {
      r.joints.fill(0.0);  // the rest pose; the output stage clamps it into the ranges
    }
    return r;
  }

  const GraspType grasp = hybrid_.mode == SwitchMode::kStateless ? rec.gt : latch(rec, g);
  if (grasp == GraspType::kNone) {
    r.joints = joint_space_mapping(g, joint_space_);
    return r;
  }
  r.mode = OutputMode::kPose;
  r.gt = grasp;
  r.progress = grasp_progress(g, grasp);
  r.joints = pose_mapping(grasp, r.progress, poses_);
  return r;
}

GraspType HybridMapping::latch(const Recognition& rec, const NormalisedGlove& g) {
  if (latched_ != GraspType::kNone) {
    const bool let_go = rec.alpha[alpha_index(latched_)] < hybrid_.tau_exit ||
                        grasp_progress(g, latched_) < hybrid_.k_release;
    if (!let_go) return latched_;
    latched_ = GraspType::kNone;
    candidate_ = GraspType::kNone;
    candidate_count_ = 0;
  }
  GraspType c = grasp_type(rec.alpha, hybrid_.tau_enter);
  if (c != GraspType::kNone && grasp_progress(g, c) < hybrid_.k_release) c = GraspType::kNone;
  if (c == GraspType::kNone) {
    candidate_ = c;
    candidate_count_ = 0;
    return GraspType::kNone;
  }
  candidate_count_ = c == candidate_ ? candidate_count_ + 1 : 1;
  candidate_ = c;
  if (candidate_count_ >= hybrid_.enter_samples) latched_ = c;
  return latched_;
}

void HybridMapping::shape_output(MappingResult& r, std::int64_t stamp_ns) {
  SahJoints out = r.joints;
  if (has_last_) {
    const bool switched = r.mode != last_mode_ || r.gt != last_gt_;
    if (switched && hybrid_.blend_s > 0.0) {
      blending_ = true;
      blend_start_ns_ = stamp_ns;
      blend_from_ = last_output_;
    }
    if (blending_) {
      const double s = elapsed_s(blend_start_ns_, stamp_ns) / hybrid_.blend_s;
      if (s >= 1.0) {
        blending_ = false;
      } else {
        for (std::size_t j = 0; j < kSahJointCount; ++j) {
          out[j] = blend_from_[j] + s * (out[j] - blend_from_[j]);
        }
      }
    }
    if (hybrid_.max_joint_speed_rad_s > 0.0) {
      const double dt_s = elapsed_s(last_stamp_ns_, stamp_ns);
      const double max_step = hybrid_.max_joint_speed_rad_s * dt_s;
      for (std::size_t j = 0; j < kSahJointCount; ++j) {
        out[j] = std::clamp(out[j], last_output_[j] - max_step, last_output_[j] + max_step);
      }
    }
  }
  for (std::size_t j = 0; j < kSahJointCount; ++j) {
    const Range& range = joint_space_.joint_ranges[j];
    out[j] = std::clamp(out[j], range.min, range.max);
  }
  r.joints = out;
  last_stamp_ns_ = has_last_ ? std::max(last_stamp_ns_, stamp_ns) : stamp_ns;
  has_last_ = true;
  last_output_ = out;
  last_mode_ = r.mode;
  last_gt_ = r.gt;
}

}  // namespace teleop::mapping
