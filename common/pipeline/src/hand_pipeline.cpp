#include "teleop/pipeline/hand_pipeline.hpp"

#include "teleop/core/error.hpp"
#include "teleop/learning/model_file.hpp"

namespace teleop::pipeline {

std::string_view glove_kind_name(GloveKind g) { return gloves::glove_model(g).name; }

HandPipeline::HandPipeline(const std::string& mapping, const config::MappingConfig& config,
                           const std::string& config_file)
    : name_(mapping) {
  const std::string where = config_file.empty() ? "(built-in defaults)" : config_file;
  const auto& l = config.learned;
  try {
    if (mapping == "gesture") {
      gesture_.emplace(gesture::load_gesture_model(l.gesture_model), l.waypoints);
    } else if (mapping == "direct") {
      direct_.emplace(gesture::load_direct_model(l.direct_model), l.groups, l.direct_model);
    } else if (const auto kind = mapping::mapping_kind_from_name(mapping)) {
      paper1_.emplace(*kind, config.joint_space, config.fuzzy, config.poses, config.hybrid);
    } else {
      throw ConfigError(where, "mapping", mapping, "joint, fuzzy, hybrid, gesture or direct");
    }
  } catch (const learning::ModelError& e) {
    throw ConfigError(where, e.what());
  }
  channels_ = paper1_ ? config.joint_space.layout.channel_count : gesture::kGloveAngles;
}

GloveKind HandPipeline::glove() const {
  return paper1_ ? GloveKind::kCyberGloveRaw22 : GloveKind::kJointAngles20;
}
std::size_t HandPipeline::channels() const { return channels_; }
bool HandPipeline::reads(GloveKind g) const {
  if (g == glove()) return true;
  // The 18-sensor glove's values go into the 22 channels by their fixed channel numbers.
  return paper1_ && g == GloveKind::kCyberGloveRaw18 && channels_ == gloves::glove_model(GloveKind::kCyberGloveRaw22).count;
}
std::size_t HandPipeline::channels(GloveKind g) const {
  return g == glove() ? channels_ : gloves::glove_model(g).count;
}
std::size_t HandPipeline::joints() const {
  return paper1_ ? mapping::kSahJointCount : gesture::kMotors;
}

StepStatus HandPipeline::step(GloveKind glove_kind, std::span<const double> values,
                              std::int64_t stamp_ns, HandOutput& out) {
  if (!reads(glove_kind)) return StepStatus::kWrongGlove;
  if (paper1_) {
    mapping::AbsentChannels absent;
    if (glove_kind == GloveKind::kCyberGloveRaw18) {
      if (values.size() != gloves::kRaw18Channels.size()) return StepStatus::kBadValues;
      // The absent channels hold 0 here, and the mapping never reads them.
      channels22_.assign(channels_, 0.0);
      for (std::size_t k = 0; k < values.size(); ++k) {
        channels22_[gloves::kRaw18Channels[k]] = values[k];
      }
      for (const std::size_t c : gloves::kRaw18Absent) absent.set(c);
      values = channels22_;
    }
    const auto r = paper1_->step(values, stamp_ns, absent);
    if (!r) return StepStatus::kBadValues;
    out.mode = r->mode == mapping::OutputMode::kPose ? CommandMode::kPose : CommandMode::kJoint;
    out.grasp_type = mapping::gt_of(r->gt);
    out.progress = r->progress;
    out.alpha = r->alpha;
    out.joints.assign(r->joints.begin(), r->joints.end());
    return StepStatus::kOk;
  }
  const auto r = gesture_ ? gesture_->map(values) : direct_->map(values);
  if (!r) return StepStatus::kBadValues;
  out.mode = gesture_ ? CommandMode::kGesture : CommandMode::kDirect;
  out.grasp_type = r->gesture;
  out.progress = r->progress;
  out.alpha = {};
  out.joints.assign(r->motors.begin(), r->motors.end());
  return StepStatus::kOk;
}

}  // namespace teleop::pipeline
