// Calibration: the ranges found from the synthetic user playing the protocol are that user's
// true sensor ranges; a channel that did not move is reported and keeps its range; the file
// written reads back into the mapping config; and a calibrated mapping differs from the
// uncalibrated one exactly as paper 1's normalisation says.

#include "teleop/calibration/calibration.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "teleop/config/mapping_config.hpp"
#include "teleop/core/error.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/mapping/joint_space.hpp"
#include "teleop/synthetic/synthetic_calibration.hpp"

namespace teleop::calibration {
namespace {

std::vector<mapping::Range> nominal() { return std::vector<mapping::Range>(22, {0.0, 255.0}); }

std::vector<std::vector<double>> play_protocol(synthetic::SyntheticCalibration& user,
                                               double rate_hz = 100.0) {
  std::vector<std::vector<double>> samples;
  for (double t = 0.0; t < protocol_duration_s(); t += 1.0 / rate_hz) {
    samples.push_back(user.sample(t));
  }
  return samples;
}

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "/calib_" + std::to_string(::getpid()) + "_" + name;
}

TEST(Calibration, RecoversTheSyntheticUsersTrueRangesWithinTwoCounts) {
  for (std::uint64_t seed : {1u, 7u, 99u}) {
    synthetic::SyntheticCalibration user({seed, 1.0});
    const Result r = compute(play_protocol(user), nominal());
    ASSERT_EQ(r.channels.size(), 22u);
    for (std::size_t c = 0; c < 22; ++c) {
      if (c == synthetic::SyntheticCalibration::kStillChannel) continue;
      SCOPED_TRACE("seed " + std::to_string(seed) + " channel " + std::to_string(c));
      EXPECT_TRUE(r.channels[c].moved);
      EXPECT_NEAR(r.channels[c].range.min, user.true_ranges()[c].min, 2.0);
      EXPECT_NEAR(r.channels[c].range.max, user.true_ranges()[c].max, 2.0);
    }
  }
}

TEST(Calibration, PercentilesIgnoreASingleSpikeThatRawExtremesWouldTake) {
  synthetic::SyntheticCalibration user({7, 1.0});
  auto samples = play_protocol(user);
  samples[100][6] = 255.0;  // one glitch on the index proximal sensor
  samples[200][6] = 0.0;
  const Result r = compute(samples, nominal());
  EXPECT_NEAR(r.channels[6].range.max, user.true_ranges()[6].max, 2.0);
  EXPECT_NEAR(r.channels[6].range.min, user.true_ranges()[6].min, 2.0);
}

TEST(Calibration, FlagsAChannelThatNeverMovedAndKeepsItsPreviousRange) {
  synthetic::SyntheticCalibration user({7, 1.0});
  std::vector<mapping::Range> previous = nominal();
  previous[21] = {10.0, 200.0};
  const Result r = compute(play_protocol(user), previous);
  EXPECT_EQ(r.unmoved(), std::vector<std::size_t>{21});
  EXPECT_FALSE(r.channels[21].moved);
  EXPECT_EQ(r.channels[21].range, (mapping::Range{10.0, 200.0}));
  EXPECT_LT(r.channels[21].seen.max - r.channels[21].seen.min, 25.0);
}

TEST(Calibration, AnEighteenSensorGlovesSamplesCalibrateItsChannelsAndLeaveTheDipOnesAbsent) {
  synthetic::SyntheticCalibration user({7, 1.0});
  std::vector<mapping::Range> previous = nominal();
  previous[12] = {5.0, 250.0};
  std::vector<std::vector<double>> samples;
  for (const std::vector<double>& s : play_protocol(user)) {
    std::vector<double> raw18;
    for (const std::size_t c : gloves::kRaw18Channels) raw18.push_back(s[c]);
    samples.push_back(raw18);
  }
  const std::vector<std::size_t> channels(gloves::kRaw18Channels.begin(),
                                          gloves::kRaw18Channels.end());
  const Result r = compute(samples, previous, {}, channels);
  ASSERT_EQ(r.channels.size(), 22u);
  EXPECT_EQ(r.samples, samples.size());
  EXPECT_EQ(r.absent(), (std::vector<std::size_t>{8, 12, 16, 20}));
  EXPECT_EQ(r.unmoved(), std::vector<std::size_t>{synthetic::SyntheticCalibration::kStillChannel})
      << "absent channels are not 'barely moved'";
  EXPECT_EQ(r.channels[12].range, (mapping::Range{5.0, 250.0}));
  for (const std::size_t c : {6u, 7u, 9u, 10u}) {
    EXPECT_NEAR(r.channels[c].range.min, user.true_ranges()[c].min, 2.0) << c;
    EXPECT_NEAR(r.channels[c].range.max, user.true_ranges()[c].max, 2.0) << c;
  }
  // A 22-wide sample is not of this glove.
  samples.push_back(std::vector<double>(22, 100.0));
  EXPECT_EQ(compute(samples, previous, {}, channels).samples, samples.size() - 1);
  EXPECT_THROW((void)compute(samples, previous, {}, {0, 0}), Error);
  EXPECT_THROW((void)compute(samples, previous, {}, {22}), Error);
}

TEST(Calibration, SkipsSamplesOfAnotherWidthOrWithNonFiniteValues) {
  synthetic::SyntheticCalibration user({7, 1.0});
  auto samples = play_protocol(user);
  const std::size_t n = samples.size();
  samples.push_back(std::vector<double>(20, 1.0));
  samples.push_back(samples[0]);
  samples.back()[3] = std::nan("");
  EXPECT_EQ(compute(samples, nominal()).samples, n);
}

TEST(Calibration, FailsClearlyWithNoUsableSampleOrBadPercentiles) {
  try {
    (void)compute({std::vector<double>(5, 1.0)}, nominal());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "calibration: no usable sample (1 samples, none with 22 finite values)");
  }
  Options bad;
  bad.low_percentile = 60.0;
  bad.high_percentile = 40.0;
  EXPECT_THROW((void)compute({std::vector<double>(22, 1.0)}, nominal(), bad), Error);
}

TEST(CalibrationFile, WrittenFileReadsBackIntoTheMappingConfig) {
  synthetic::SyntheticCalibration user({7, 1.0});
  const Result r = compute(play_protocol(user), nominal());
  const std::string path = temp("dir/alice.yaml");
  write_file(path, r, {}, {"alice", "unit test"});
  config::MappingConfig config;
  EXPECT_EQ(config::apply_calibration_file(path, config), "alice");
  for (std::size_t c = 0; c < 22; ++c) {
    EXPECT_NEAR(config.joint_space.channel_ranges[c].min, r.channels[c].range.min, 0.005);
    EXPECT_NEAR(config.joint_space.channel_ranges[c].max, r.channels[c].range.max, 0.005);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(CalibrationFile, RejectsAnUnknownKeyAndARangeThatIsNotIncreasing) {
  const std::string unknown = temp("unknown.yaml");
  synthetic::SyntheticCalibration user({7, 1.0});
  write_file(unknown, compute(play_protocol(user), nominal()), {}, {"x", "unit test"});
  std::ofstream(unknown, std::ios::app) << "colour: red\n";
  config::MappingConfig config;
  try {
    (void)config::apply_calibration_file(unknown, config);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos) << e.what();
  }
  const std::string reversed = temp("reversed.yaml");
  {
    std::ofstream out(reversed);
    out << "user: x\ncalibration:\n  x_min: [";
    for (int c = 0; c < 22; ++c) out << (c ? ", " : "") << (c == 4 ? 200 : 10);
    out << "]\n  x_max: [";
    for (int c = 0; c < 22; ++c) out << (c ? ", " : "") << 100;
    out << "]\n";
  }
  try {
    (void)config::apply_calibration_file(reversed, config);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.x_min[4]: got 200"), std::string::npos)
        << e.what();
  }
}

TEST(CalibrationFile, AUserNameResolvesToConfigCalibrationUserYaml) {
  const std::string dir = temp("cwd");
  std::filesystem::create_directories(dir + "/config/calibration");
  std::ofstream(dir + "/config/calibration/bob.yaml") << "x";
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  EXPECT_EQ(config::resolve_calibration("bob"), "config/calibration/bob.yaml");
  EXPECT_THROW((void)config::resolve_calibration("carol"), ConfigError);
  std::filesystem::current_path(old);
}

TEST(CalibratedMapping, DiffersFromTheNominalOneExactlyAsTheNormalisationSays) {
  // norm_c(x) = Sat((x - x_min_c) / (x_max_c - x_min_c)): mapping raw x with calibration
  // [x_min, x_max] equals mapping x' = 255 (x - x_min) / (x_max - x_min) with 0..255.
  synthetic::SyntheticCalibration user({7, 1.0});
  const Result r = compute(play_protocol(user), nominal());
  mapping::JointSpaceConfig calibrated;
  calibrated.channel_ranges = r.ranges();
  const mapping::JointSpaceConfig uncalibrated;
  synthetic::SyntheticCalibration probe({8, 1.0});
  int differing = 0;
  for (double t = 0.0; t < protocol_duration_s(); t += 0.37) {
    const std::vector<double> raw = probe.sample(t);
    std::vector<double> rescaled(raw.size());
    for (std::size_t c = 0; c < raw.size(); ++c) {
      const mapping::Range& k = calibrated.channel_ranges[c];
      rescaled[c] = 255.0 * (raw[c] - k.min) / (k.max - k.min);
    }
    const auto a = mapping::joint_space_mapping(raw, calibrated);
    const auto b = mapping::joint_space_mapping(rescaled, uncalibrated);
    const auto plain = mapping::joint_space_mapping(raw, uncalibrated);
    ASSERT_TRUE(a && b && plain);
    for (std::size_t j = 0; j < a->size(); ++j) EXPECT_NEAR((*a)[j], (*b)[j], 1e-9);
    if (*a != *plain) ++differing;
  }
  EXPECT_GT(differing, 0);  // the calibration does change the commands
}

}  // namespace
}  // namespace teleop::calibration
