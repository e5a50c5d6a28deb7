// load_mapping_config: the glove, calibration, sah, joint_space, fuzzy, poses, hybrid and wrist
// sections.

#include "teleop/config/mapping_config.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/mapping/joint_space.hpp"
#include "temp_dir.hpp"

namespace teleop::config {
namespace {

struct Thrown {
  std::string what;
  std::string key;
};

/// The ConfigError that loading `path` throws.
Thrown load_error(const std::string& path) {
  try {
    (void)load_mapping_config(path);
  } catch (const ConfigError& e) {
    return {e.what(), e.key()};
  }
  return {"(no ConfigError thrown)", ""};
}

/// A YAML flow list of `n` copies of `value`, with element `i` replaced by `at_i`.
std::string list_of(std::size_t n, const std::string& value, std::size_t i = 0,
                    const std::string& at_i = "") {
  std::string out = "[";
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) out += ", ";
    out += (k == i && !at_i.empty()) ? at_i : value;
  }
  return out + "]";
}

void expect_default_wrist(const mapping::WristMappingConfig& w) {
  const mapping::WristMappingConfig d;
  EXPECT_EQ(w.tracker_origin, d.tracker_origin);
  EXPECT_EQ(w.arm_origin, d.arm_origin);
  EXPECT_EQ(w.translation_scale, d.translation_scale);
  EXPECT_EQ(w.workspace_min, d.workspace_min);
  EXPECT_EQ(w.workspace_max, d.workspace_max);
}

class MappingConfigTest : public teleop::test::TempDirTest {
 protected:
  /// The message loading `yaml` gives, after the file's path.
  std::string message_for(const std::string& yaml) const {
    const std::string path = write_file("bad.yaml", yaml);
    const std::string what = load_error(path).what;
    return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
  }
};

TEST_F(MappingConfigTest, GivesTheDefaultsForAnEmptyPath) {
  const MappingConfig c = load_mapping_config("");
  EXPECT_EQ(c.joint_space, mapping::JointSpaceConfig{});
  expect_default_wrist(c.wrist);
}

TEST_F(MappingConfigTest, GivesTheDefaultsForAnEmptyFile) {
  const MappingConfig c = load_mapping_config(write_file("empty.yaml", ""));
  EXPECT_EQ(c.joint_space, mapping::JointSpaceConfig{});
  expect_default_wrist(c.wrist);
}

TEST_F(MappingConfigTest, DefaultsAreThePapersValues) {
  const mapping::JointSpaceConfig c = load_mapping_config("").joint_space;
  EXPECT_EQ(c.mu_deg, 6.0);
  EXPECT_EQ(c.layout.channel_count, 22u);
  ASSERT_EQ(c.channel_ranges.size(), 22u);
  for (const mapping::Range& r : c.channel_ranges) EXPECT_EQ(r, (mapping::Range{0.0, 255.0}));
}

TEST_F(MappingConfigTest, ReadsEverySection) {
  const std::string path = write_file(
      "full.yaml",
      "glove:\n"
      "  channels: 22\n"
      "  layout: {thumb_base: 21, index_proximal: 0}\n"
      "calibration:\n"
      "  x_min: " + list_of(22, "10", 3, "20") + "\n"
      "  x_max: " + list_of(22, "240") + "\n"
      "sah:\n"
      "  y_min_rad: " + list_of(13, "-0.3") + "\n"
      "  y_max_rad: " + list_of(13, "1.6", 12, "1.65") + "\n"
      "joint_space: {mu_deg: 4.5}\n"
      "wrist:\n"
      "  tracker_origin_m: [0.1, 0.2, 0.3]\n"
      "  arm_origin_m: [0.4, 0.0, 0.5]\n"
      "  workspace_min_m: [0.0, -1.0, 0.0]\n"
      "  workspace_max_m: [1.0, 1.0, 1.0]\n"
      "  translation_scale: 1.5\n");
  const MappingConfig c = load_mapping_config(path);
  const mapping::JointSpaceConfig& js = c.joint_space;
  EXPECT_EQ(js.layout.thumb_base, 21u);
  EXPECT_EQ(js.layout.index_proximal, 0u);
  EXPECT_EQ(js.layout.ring_distal, 16u);  // untouched keys keep the defaults
  ASSERT_EQ(js.channel_ranges.size(), 22u);
  EXPECT_EQ(js.channel_ranges[3], (mapping::Range{20.0, 240.0}));
  EXPECT_EQ(js.channel_ranges[4], (mapping::Range{10.0, 240.0}));
  EXPECT_EQ(js.joint_ranges[0], (mapping::Range{-0.3, 1.6}));
  EXPECT_EQ(js.joint_ranges[12], (mapping::Range{-0.3, 1.65}));
  EXPECT_EQ(js.mu_deg, 4.5);
  EXPECT_EQ(c.wrist.tracker_origin, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(c.wrist.arm_origin, Eigen::Vector3d(0.4, 0.0, 0.5));
  EXPECT_EQ(c.wrist.workspace_min, Eigen::Vector3d(0.0, -1.0, 0.0));
  EXPECT_EQ(c.wrist.workspace_max, Eigen::Vector3d(1.0, 1.0, 1.0));
  EXPECT_EQ(c.wrist.translation_scale, 1.5);
}

TEST_F(MappingConfigTest, ResizesTheCalibrationToAnotherGlovesChannelCount) {
  const MappingConfig c = load_mapping_config(write_file("g17.yaml", "glove: {channels: 17}\n"));
  EXPECT_EQ(c.joint_space.layout.channel_count, 17u);
  ASSERT_EQ(c.joint_space.channel_ranges.size(), 17u);
  EXPECT_TRUE(mapping::joint_space_mapping(std::vector<double>(17, 100.0), c.joint_space));
}

TEST_F(MappingConfigTest, RejectsXMinNotBelowXMaxNamingTheChannel) {
  const std::string path = write_file(
      "cal.yaml", "calibration:\n  x_min: " + list_of(22, "0", 4, "200") + "\n  x_max: " +
                      list_of(22, "255", 4, "100") + "\n");
  const Thrown e = load_error(path);
  EXPECT_EQ(e.key, "calibration.x_min[4]");
  EXPECT_EQ(e.what, path +
                        ": calibration.x_min[4]: got 200.000000, expected x_min < x_max "
                        "(x_max[4] is 100.000000)");
}

TEST_F(MappingConfigTest, RejectsXMinEqualToXMax) {
  const std::string path =
      write_file("cal.yaml", "calibration:\n  x_max: " + list_of(22, "255", 21, "0") + "\n");
  EXPECT_EQ(load_error(path).key, "calibration.x_min[21]");
}

TEST_F(MappingConfigTest, RejectsACalibrationListOfTheWrongLength) {
  const std::string path = write_file("cal.yaml", "calibration:\n  x_min: " + list_of(21, "0") +
                                                      "\n");
  EXPECT_EQ(load_error(path).what,
            path + ": calibration.x_min: got a list of 21, expected a list of 22 elements");
}

TEST_F(MappingConfigTest, RejectsYMinNotBelowYMaxNamingTheJoint) {
  const std::string path = write_file(
      "sah.yaml", "sah:\n  y_min_rad: " + list_of(13, "0", 2, "1.0") + "\n  y_max_rad: " +
                      list_of(13, "1.5", 2, "0.5") + "\n");
  const Thrown e = load_error(path);
  EXPECT_EQ(e.key, "sah.y_min_rad[2]");
  EXPECT_EQ(e.what, path +
                        ": sah.y_min_rad[2]: got 1.000000, expected y_min < y_max "
                        "(y_max_rad[2] is 0.500000)");
}

TEST_F(MappingConfigTest, RejectsAJointLimitBeyondTheCodecsRange) {
  const std::string path =
      write_file("sah.yaml", "sah:\n  y_min_rad: " + list_of(13, "0", 0, "-4") + "\n");
  EXPECT_EQ(load_error(path).what,
            path + ": sah.y_min_rad[0]: got '-4', expected a number in [-3.2, 3.2]");
}

TEST_F(MappingConfigTest, RejectsALayoutIndexNotBelowTheChannelCount) {
  const std::string path =
      write_file("layout.yaml", "glove:\n  channels: 22\n  layout:\n    thumb_base: 22\n");
  const Thrown e = load_error(path);
  EXPECT_EQ(e.key, "glove.layout.thumb_base");
  EXPECT_EQ(e.what, path + ": glove.layout.thumb_base: got '22', expected an integer in [0, 21]");
}

TEST_F(MappingConfigTest, RejectsADefaultLayoutThatNoLongerFitsFewerChannels) {
  // The default layout reads channels up to 16; middle_proximal (10) is the first misfit.
  const std::string path = write_file("layout.yaml", "glove: {channels: 10}\n");
  const Thrown e = load_error(path);
  EXPECT_EQ(e.key, "glove.layout.middle_proximal");
  EXPECT_EQ(e.what, path + ": glove.layout.middle_proximal: got 10 (the default), expected a "
                           "channel below glove.channels = 10");
}

TEST_F(MappingConfigTest, RejectsAChannelCountOutOfRange) {
  const std::string path = write_file("glove.yaml", "glove: {channels: 0}\n");
  EXPECT_EQ(load_error(path).what,
            path + ": glove.channels: got '0', expected an integer in [1, 32]");
}

TEST_F(MappingConfigTest, RejectsMuOutOfRange) {
  const std::string path = write_file("mu.yaml", "joint_space: {mu_deg: 31}\n");
  EXPECT_EQ(load_error(path).what,
            path + ": joint_space.mu_deg: got '31', expected a number in [0, 30]");
}

TEST_F(MappingConfigTest, RejectsAnEmptyWorkspaceBox) {
  const std::string path = write_file(
      "wrist.yaml", "wrist:\n  workspace_min_m: [0, 1, 0]\n  workspace_max_m: [1, 1, 1]\n");
  EXPECT_EQ(load_error(path).what,
            path + ": wrist.workspace_min_m: got a box with min >= max on axis 1, expected "
                   "workspace_min_m < workspace_max_m on every axis");
}

TEST_F(MappingConfigTest, RejectsAWristVectorOfTheWrongLength) {
  const std::string path = write_file("wrist.yaml", "wrist: {arm_origin_m: [0.5, 0]}\n");
  EXPECT_EQ(load_error(path).what,
            path + ": wrist.arm_origin_m: got a list of 2, expected a list of 3 elements");
}

TEST_F(MappingConfigTest, RejectsAnUnknownKeyInEverySection) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"glove: {chanels: 22}\n", "glove.chanels"},
      {"glove: {layout: {thumb: 2}}\n", "glove.layout.thumb"},
      {"calibration: {xmin: [0]}\n", "calibration.xmin"},
      {"sah: {y_min: [0]}\n", "sah.y_min"},
      {"joint_space: {mu: 6}\n", "joint_space.mu"},
      {"wrist: {scale: 1}\n", "wrist.scale"},
      {"mapper: {rate_hz: 100}\n", "mapper"},
  };
  for (const auto& [text, key] : cases) {
    const std::string path = write_file("unknown.yaml", text);
    EXPECT_EQ(load_error(path).what,
              path + ": " + key + ": got an unknown key, expected one of the documented keys")
        << text;
  }
}

// --- fuzzy, poses, hybrid -------------------------------------------------------------------

TEST_F(MappingConfigTest, TheShippedFileHoldsExactlyTheBuiltInDefaults) {
  const MappingConfig c =
      load_mapping_config(std::string(TELEOP_SOURCE_DIR) + "/config/mapping/sah_cyberglove.yaml");
  EXPECT_EQ(c.joint_space, mapping::JointSpaceConfig{});
  EXPECT_EQ(c.fuzzy, mapping::FuzzyConfig{});
  EXPECT_EQ(c.poses, mapping::PoseConfig{});
  EXPECT_EQ(c.hybrid, mapping::HybridConfig{});
  expect_default_wrist(c.wrist);
  EXPECT_TRUE(c == MappingConfig{});
}

TEST_F(MappingConfigTest, ComparesConfigsFieldByField) {
  MappingConfig a;
  MappingConfig b;
  EXPECT_TRUE(a == b);
  b.fuzzy.rules.pop_back();
  EXPECT_FALSE(a == b);
  b = a;
  b.poses.poses[8].closed[12] = 0.5;
  EXPECT_FALSE(a == b);
  b = a;
  b.wrist.arm_origin.x() = 0.0;
  EXPECT_FALSE(a == b);
}

TEST_F(MappingConfigTest, ReadsTheFuzzyPosesAndHybridSections) {
  const std::string path = write_file("fuzzy.yaml",
                                      "fuzzy:\n"
                                      "  weights: {index: [0.1, 0.2, 0.3]}\n"
                                      "  proximal_gain: 10\n"
                                      "  edges:\n"
                                      "    thumb_roll: {b_rises: [0.1, 0.2], c_rises: [0.8, 0.9]}\n"
                                      "    ring_flexion: {b_falls: [0.6, 0.7]}\n"
                                      "  rules:\n"
                                      "    - 'C A A C C - - -> TIe'\n"
                                      "    - '- - - - - - A -> disk'\n"
                                      "  tau: 0.4\n"
                                      "poses:\n"
                                      "  sphere: {closed: " +
                                          list_of(13, "0.1", 1, "-0.2") +
                                          "}\n"
                                          "hybrid:\n"
                                          "  mode: latched\n"
                                          "  tau_enter: 0.6\n"
                                          "  tau_exit: 0.6\n"
                                          "  enter_samples: 4\n"
                                          "  k_release: 0.2\n"
                                          "  blend_s: 0.25\n"
                                          "  max_joint_speed_rad_s: 3.5\n");
  const MappingConfig c = load_mapping_config(path);
  const mapping::FuzzyConfig d;
  EXPECT_EQ(c.fuzzy.weights[1], (mapping::FlexionWeights{0.1, 0.2, 0.3}));
  EXPECT_EQ(c.fuzzy.weights[0], d.weights[0]);
  EXPECT_EQ(c.fuzzy.proximal_gain, 10.0);
  EXPECT_EQ(c.fuzzy.sets[0].a_falls, d.sets[0].a_falls);
  EXPECT_EQ(c.fuzzy.sets[0].b_rises, (mapping::Edge{0.1, 0.2}));
  EXPECT_EQ(c.fuzzy.sets[0].c_rises, (mapping::Edge{0.8, 0.9}));
  EXPECT_EQ(c.fuzzy.sets[mapping::kRingFlexion].b_falls, (mapping::Edge{0.6, 0.7}));
  ASSERT_EQ(c.fuzzy.rules.size(), 2u);
  using mapping::Term;
  EXPECT_EQ(c.fuzzy.rules[0], (mapping::FuzzyRule{{Term::kC, Term::kA, Term::kA, Term::kC, Term::kC,
                                                   Term::kAny, Term::kAny},
                                                  mapping::GraspType::kTIe}));
  EXPECT_EQ(c.fuzzy.rules[1].then, mapping::GraspType::kDisk);
  EXPECT_EQ(c.fuzzy.rules[1].when[6], Term::kA);
  EXPECT_EQ(c.fuzzy.tau, 0.4);
  EXPECT_EQ(c.poses.poses[7].closed[1], -0.2);
  EXPECT_EQ(c.poses.poses[7].closed[0], 0.1);
  EXPECT_EQ(c.poses.poses[7].open, mapping::PoseConfig{}.poses[7].open);
  EXPECT_EQ(c.hybrid.mode, mapping::SwitchMode::kLatched);
  EXPECT_EQ(c.hybrid.tau_enter, 0.6);
  EXPECT_EQ(c.hybrid.tau_exit, 0.6);
  EXPECT_EQ(c.hybrid.enter_samples, 4);
  EXPECT_EQ(c.hybrid.k_release, 0.2);
  EXPECT_EQ(c.hybrid.blend_s, 0.25);
  EXPECT_EQ(c.hybrid.max_joint_speed_rad_s, 3.5);
}

TEST_F(MappingConfigTest, RejectsANegativeWeight) {
  EXPECT_EQ(message_for("fuzzy: {weights: {ring: [0.1, -0.5, 1]}}\n"),
            "fuzzy.weights.ring[1]: got '-0.5', expected a number >= 0");
}

TEST_F(MappingConfigTest, RejectsWeightsOfTheWrongLength) {
  EXPECT_EQ(message_for("fuzzy: {weights: {thumb: [0.7, 0.3]}}\n"),
            "fuzzy.weights.thumb: got a list of 2, expected a list of 3 elements");
}

TEST_F(MappingConfigTest, RejectsAnEdgeWhoseAIsNotBelowB) {
  EXPECT_EQ(message_for("fuzzy: {edges: {index_flexion: {b_falls: [0.65, 0.55]}}}\n"),
            "fuzzy.edges.index_flexion.b_falls: got [0.65, 0.55], expected an edge [a, b] with "
            "a < b");
  EXPECT_EQ(message_for("fuzzy: {edges: {thumb_roll: {a_falls: [0.3, 0.3]}}}\n"),
            "fuzzy.edges.thumb_roll.a_falls: got [0.3, 0.3], expected an edge [a, b] with a < b");
}

TEST_F(MappingConfigTest, RejectsAnEdgeOutsideTheUnitInterval) {
  EXPECT_EQ(message_for("fuzzy: {edges: {middle_flexion: {c_rises: [0.7, 1.5]}}}\n"),
            "fuzzy.edges.middle_flexion.c_rises[1]: got '1.5', expected a number in [0, 1]");
}

TEST_F(MappingConfigTest, RejectsAnUnknownFuzzyVariable) {
  EXPECT_EQ(message_for("fuzzy: {edges: {little_flexion: {a_falls: [0.1, 0.2]}}}\n"),
            "fuzzy.edges.little_flexion: got an unknown key, expected one of the documented keys");
}

TEST_F(MappingConfigTest, RejectsARuleNamingAnUnknownGrasp) {
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A A C C - - -> pinch']}\n"),
            "fuzzy.rules[0]: got 'pinch', expected a grasp type, one of "
            "TIe|TIf|TIMe|TIMf|TIMRe|TIMRf|tripod|sphere|disk");
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A A C C - - -> TIe', 'B A A C C - - -> none']}\n"),
            "fuzzy.rules[1]: got 'none', expected a grasp type, one of "
            "TIe|TIf|TIMe|TIMf|TIMRe|TIMRf|tripod|sphere|disk");
}

TEST_F(MappingConfigTest, RejectsARuleWithAnUnknownMembershipLetter) {
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A D C C - - -> TIe']}\n"),
            "fuzzy.rules[0]: got 'D' for index_flexion, expected one of A|B|C|-");
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A a C C - - -> TIe']}\n"),
            "fuzzy.rules[0]: got 'a' for index_flexion, expected one of A|B|C|-");
}

TEST_F(MappingConfigTest, RejectsSetCForTheThumbRollWhichHasNone) {
  EXPECT_EQ(message_for("fuzzy: {rules: ['C A A C C - - -> TIe']}\n"),
            "fuzzy.rules[0]: got 'C' for thumb_roll, expected one of A|B|- (thumb_roll has no "
            "set C)");
}

TEST_F(MappingConfigTest, RejectsARuleWithTheWrongNumberOfAntecedents) {
  const std::string expected =
      "expected 7 antecedents (A, B, C or - for V_R^T V_F^T V_F^I V_F^M V_F^R V_A^IM V_A^MR), "
      "'->' and a grasp type, e.g. 'B A A C C - - -> TIe'";
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A A C C - -> TIe']}\n"),
            "fuzzy.rules[0]: got 'B A A C C - -> TIe', " + expected);
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A A C C - - - -> TIe']}\n"),
            "fuzzy.rules[0]: got 'B A A C C - - - -> TIe', " + expected);
  EXPECT_EQ(message_for("fuzzy: {rules: ['B A A C C - - TIe']}\n"),
            "fuzzy.rules[0]: got 'B A A C C - - TIe', " + expected);
}

TEST_F(MappingConfigTest, RejectsARuleWithNoAntecedent) {
  EXPECT_EQ(message_for("fuzzy: {rules: ['- - - - - - - -> TIe']}\n"),
            "fuzzy.rules[0]: got '- - - - - - - -> TIe', expected at least one antecedent "
            "other than -");
}

TEST_F(MappingConfigTest, RejectsAnEmptyRuleList) {
  EXPECT_EQ(message_for("fuzzy: {rules: []}\n"),
            "fuzzy.rules: got an empty list, expected at least one rule");
}

TEST_F(MappingConfigTest, RejectsTauOutsideTheUnitInterval) {
  EXPECT_EQ(message_for("fuzzy: {tau: 1.2}\n"),
            "fuzzy.tau: got '1.2', expected a number in [0, 1]");
  EXPECT_EQ(message_for("hybrid: {tau_enter: -0.1}\n"),
            "hybrid.tau_enter: got '-0.1', expected a number in [0, 1]");
}

TEST_F(MappingConfigTest, RejectsAPoseOfTheWrongLength) {
  EXPECT_EQ(message_for("poses: {TIe: {open: " + list_of(12, "0") + "}}\n"),
            "poses.TIe.open: got a list of 12, expected a list of 13 elements");
}

TEST_F(MappingConfigTest, RejectsAPoseOutsideTheJointRanges) {
  EXPECT_EQ(message_for("poses: {disk: {closed: " + list_of(13, "0", 4, "0.3") + "}}\n"),
            "poses.disk.closed[4]: got 0.3, expected a value within sah joint 4's range "
            "[-0.2617993877991494, 0.2617993877991494] rad");
}

TEST_F(MappingConfigTest, RejectsADefaultPoseThatANarrowedJointRangeNoLongerHolds) {
  // Thumb base limited to 60 deg: the TIMe pose at 80 deg no longer fits (TIe's 70 neither).
  EXPECT_EQ(
      message_for("sah: {y_max_rad: " + list_of(13, "1.5707963267948966", 0, "1.0472") + "}\n"),
      "poses.TIe.open[0]: got 1.2217 (the default), expected a value within sah joint 0's "
      "range [0, 1.0472] rad");
}

TEST_F(MappingConfigTest, RejectsAnUnknownGraspInPoses) {
  EXPECT_EQ(message_for("poses: {pinch: {open: " + list_of(13, "0") + "}}\n"),
            "poses.pinch: got an unknown key, expected one of the documented keys");
}

TEST_F(MappingConfigTest, RejectsTauExitAboveTauEnter) {
  EXPECT_EQ(message_for("hybrid: {tau_enter: 0.5, tau_exit: 0.6}\n"),
            "hybrid.tau_exit: got 0.6, expected tau_exit <= tau_enter (tau_enter is 0.5)");
}

TEST_F(MappingConfigTest, RejectsAnUnknownSwitchMode) {
  EXPECT_EQ(message_for("hybrid: {mode: sticky}\n"),
            "hybrid.mode: got 'sticky', expected one of stateless|latched");
}

TEST_F(MappingConfigTest, RejectsOutOfRangeHybridValues) {
  EXPECT_EQ(message_for("hybrid: {enter_samples: 0}\n"),
            "hybrid.enter_samples: got '0', expected an integer in [1, 10000]");
  EXPECT_EQ(message_for("hybrid: {k_release: 2}\n"),
            "hybrid.k_release: got '2', expected a number in [0, 1]");
  EXPECT_EQ(message_for("hybrid: {blend_s: -1}\n"),
            "hybrid.blend_s: got '-1', expected a number in [0, 60]");
  EXPECT_EQ(message_for("hybrid: {max_joint_speed_rad_s: -2}\n"),
            "hybrid.max_joint_speed_rad_s: got '-2', expected a number >= 0");
}

TEST_F(MappingConfigTest, RejectsUnknownKeysInTheNewSections) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"fuzzy: {threshold: 0.5}\n", "fuzzy.threshold"},
      {"fuzzy: {weights: {little: [0, 0, 0]}}\n", "fuzzy.weights.little"},
      {"fuzzy: {edges: {thumb_roll: {d_rises: [0, 1]}}}\n", "fuzzy.edges.thumb_roll.d_rises"},
      {"poses: {TIe: {half: [0]}}\n", "poses.TIe.half"},
      {"hybrid: {blend: 1}\n", "hybrid.blend"},
  };
  for (const auto& [text, key] : cases) {
    EXPECT_EQ(message_for(text), key + ": got an unknown key, expected one of the documented keys")
        << text;
  }
}

TEST_F(MappingConfigTest, RejectsAMissingFile) {
  const std::string path = (dir_ / "absent.yaml").string();
  EXPECT_EQ(load_error(path).what, path + ": cannot open the file (No such file or directory)");
}

// --- wrist: relative mapping keys ------------------------------------------------------------

TEST_F(MappingConfigTest, ReadsTheRelativeWristKeys) {
  const std::string path = write_file(
      "relative.yaml",
      "wrist:\n"
      "  mode: absolute\n"
      "  tracker_to_base_rpy_rad: [0.0, 0.0, 1.5707963267948966]\n"
      "  max_linear_speed: 0.1\n"
      "  max_angular_speed: 0.5\n"
      "  max_step_s: 0.02\n");
  const MappingConfig c = load_mapping_config(path);
  EXPECT_EQ(c.wrist.mode, mapping::WristMode::kAbsolute);
  EXPECT_TRUE((c.wrist.tracker_to_base * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(c.wrist.max_linear_speed, 0.1);
  EXPECT_EQ(c.wrist.max_angular_speed, 0.5);
  EXPECT_EQ(c.wrist.max_step_s, 0.02);
  EXPECT_FALSE(c == MappingConfig{});
  EXPECT_EQ(MappingConfig{}.wrist.mode, mapping::WristMode::kRelative);
}

TEST_F(MappingConfigTest, RejectsAnUnknownWristMode) {
  const std::string path = write_file("mode.yaml", "wrist: {mode: sideways}\n");
  EXPECT_EQ(load_error(path).what,
            path + ": wrist.mode: got 'sideways', expected one of relative|absolute");
}

}  // namespace
}  // namespace teleop::config
