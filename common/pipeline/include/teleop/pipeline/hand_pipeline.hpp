#pragma once
// The hand mapping pipeline: a glove sample in, a hand command out. teleop-mapper calls it
// for each teleop/glove sample and teleop-map for each line of its input, so a test of one
// is a test of both. Pure code: no DDS, no clocks, no I/O after construction.
//
//   joint | fuzzy | hybrid  paper 1 on 22 raw CyberGlove counts (the config's calibration
//                           normalises them): mapping::HybridMapping, 13 SAH joints in rad
//   gesture | direct        paper 2 on 20 glove joint angles in rad: gesture::GestureMapping
//                           or gesture::DirectMapping, 12 ADAPT motor commands in [0, 1]

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/config/mapping_config.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/hand/profile.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/mapping/hybrid.hpp"

namespace teleop::pipeline {

/// The glove a sample comes from (as the GloveSample's model says): the glove models of
/// teleop::gloves.
using gloves::GloveKind;
/// "cyberglove_raw22", "joint_angles20", "cyberglove_raw18" (the session files' names).
std::string_view glove_kind_name(GloveKind g);

/// Which mapping produced a command (as the HandCommand's mode says): the hand library's
/// modes, which a hand profile accepts or refuses (the pipeline never yields kUnknown).
/// command_mode_name gives "joint", "pose", "gesture", "direct" (teleop-map's mode column).
using hand::CommandMode;
using hand::command_mode_name;

struct HandOutput {
  CommandMode mode = CommandMode::kJoint;
  /// Paper 1: the commanded grasp's GT (0..9, 0 in joint mode); paper 2: the gesture 1..3
  /// (0 for the direct mapping).
  int grasp_type = 0;
  /// Paper 1: Algorithm 5's k of the grasp; paper 2: the gesture's progress p; in [0, 1].
  double progress = 0.0;
  /// Paper 1's memberships (Eq. 6); all 0 for the joint kind and for paper 2.
  std::array<double, 9> alpha{};
  /// 13 SAH joint setpoints in rad (paper 1) or 12 ADAPT motor commands in [0, 1] (paper 2).
  std::vector<double> joints;
};

enum class StepStatus {
  kOk,
  kWrongGlove,  // the sample's glove is not one this mapping reads
  kBadValues,   // the wrong number of values, or one the mapping reads is not finite (or
                // absent, for a layout that reads a non-distal DIP channel)
};

class HandPipeline {
 public:
  /// `mapping`: joint, fuzzy, hybrid, gesture or direct; `config` as loaded (calibration
  /// applied). Paper 2's models are loaded from the config's gesture/direct sections.
  /// @throws teleop::ConfigError naming `config_file` ("(built-in defaults)" when empty) on
  /// an unknown mapping or a missing, corrupt or mismatched model file.
  HandPipeline(const std::string& mapping, const config::MappingConfig& config,
               const std::string& config_file);

  const std::string& mapping() const { return name_; }
  /// The glove this mapping reads, its values per sample and the joints per command.
  GloveKind glove() const;
  std::size_t channels() const;
  std::size_t joints() const;
  /// True when this mapping reads samples of `g`: paper 1's read cyberglove_raw22 and, with
  /// the 22-channel layout, cyberglove_raw18 (its DIP channels absent: each finger's distal
  /// reads as its medium); paper 2's read joint_angles20.
  bool reads(GloveKind g) const;
  /// The values a sample of `g` holds for this mapping (channels() for glove()).
  std::size_t channels(GloveKind g) const;

  /// Maps one sample of `glove` stamped `stamp_ns` (ns, any epoch; paper 1's hybrid times
  /// its latching and blending by it) into `out` (its joints are reused: no allocation once
  /// sized). A refused sample leaves `out` and the state untouched. Not thread-safe.
  [[nodiscard]] StepStatus step(GloveKind glove, std::span<const double> values,
                                std::int64_t stamp_ns, HandOutput& out);

 private:
  std::string name_;
  std::optional<mapping::HybridMapping> paper1_;
  std::optional<gesture::GestureMapping> gesture_;
  std::optional<gesture::DirectMapping> direct_;
  std::size_t channels_ = 0;
  std::vector<double> channels22_;  // a cyberglove_raw18 sample in the 22 channels
};

}  // namespace teleop::pipeline
