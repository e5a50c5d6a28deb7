// load_mapping_config: the glove, calibration, sah, joint_space and wrist sections.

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

using MappingConfigTest = teleop::test::TempDirTest;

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
      "  y_min_rad: " + list_of(13, "-0.1") + "\n"
      "  y_max_rad: " + list_of(13, "1.2", 12, "1.3") + "\n"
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
  EXPECT_EQ(js.joint_ranges[0], (mapping::Range{-0.1, 1.2}));
  EXPECT_EQ(js.joint_ranges[12], (mapping::Range{-0.1, 1.3}));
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

TEST_F(MappingConfigTest, RejectsAMissingFile) {
  const std::string path = (dir_ / "absent.yaml").string();
  EXPECT_EQ(load_error(path).what, path + ": cannot open the file");
}

}  // namespace
}  // namespace teleop::config
