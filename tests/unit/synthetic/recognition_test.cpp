// The synthetic operator against paper 1's fuzzy recogniser: every grasp it performs is
// recognised as itself in most samples of its hold phase, and its free motion mostly as none.
// Prints the confusion table (performed vs recognised GT) and records it as a test property.

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "teleop/mapping/fuzzy.hpp"
#include "teleop/mapping/joint_space.hpp"
#include "teleop/synthetic/synthetic_glove.hpp"

namespace teleop {
namespace {

constexpr double kDt = 0.01;  // s, a 100 Hz glove

using Table = std::array<std::array<int, 10>, 10>;  // [performed][recognised]

std::string format(const Table& t, const char* title) {
  std::ostringstream out;
  out << title << " (rows: performed GT, columns: recognised GT)\n     ";
  for (int r = 0; r < 10; ++r) out << std::setw(6) << r;
  out << "\n";
  for (int p = 0; p < 10; ++p) {
    out << std::setw(6) << mapping::grasp_name(static_cast<mapping::GraspType>(p)) << " |";
    for (int r = 0; r < 10; ++r)
      out << std::setw(5) << t[static_cast<std::size_t>(p)][static_cast<std::size_t>(r)] << " ";
    out << "\n";
  }
  return out.str();
}

struct Confusion {
  Table hold{};  // hold phase of each grasp, and free motion
  Table all{};   // every sample
};

Confusion run(const synthetic::SyntheticGloveConfig& c, int repetitions) {
  synthetic::SyntheticGlove glove(c);
  const mapping::JointSpaceConfig js;
  const mapping::FuzzyConfig fuzzy;
  Confusion out;
  const int n = static_cast<int>(repetitions * glove.cycle_s() / kDt);
  for (int i = 0; i < n; ++i) {
    const synthetic::SyntheticGloveSample s = glove.labelled_sample(i * kDt);
    const auto g = mapping::normalise_glove(s.raw, js);
    EXPECT_TRUE(g.has_value());
    if (!g) continue;
    const int gt = mapping::gt_of(mapping::recognise(*g, fuzzy).gt);
    const auto p = static_cast<std::size_t>(s.performed);
    ++out.all[p][static_cast<std::size_t>(gt)];
    if (s.phase == synthetic::SyntheticPhase::kHold ||
        s.phase == synthetic::SyntheticPhase::kFree) {
      ++out.hold[p][static_cast<std::size_t>(gt)];
    }
  }
  return out;
}

void expect_mostly_recognised(const Table& hold, double grasp_share, double free_share) {
  for (std::size_t p = 0; p < 10; ++p) {
    int total = 0;
    for (int v : hold[p]) total += v;
    ASSERT_GT(total, 0) << "GT " << p << " never performed";
    const double share = static_cast<double>(hold[p][p]) / total;
    EXPECT_GE(share, p == 0 ? free_share : grasp_share)
        << mapping::grasp_name(static_cast<mapping::GraspType>(p)) << " recognised in " << share;
  }
}

TEST(SyntheticOperatorRecognition, RecognisesEveryGraspInMostOfItsHoldPhase) {
  synthetic::SyntheticGloveConfig c;
  const Confusion t = run(c, 3);
  const std::string table = format(t.hold, "hold phase and free motion");
  std::cout << table << format(t.all, "every sample");
  ::testing::Test::RecordProperty("confusion_hold", table);
  expect_mostly_recognised(t.hold, 0.9, 0.6);
}

TEST(SyntheticOperatorRecognition, StillRecognisesGraspsOfSmallAndLargeHandsWithNoise) {
  for (double hand : {0.85, 1.15}) {
    synthetic::SyntheticGloveConfig c;
    c.seed = 7;
    c.hand_size = hand;
    c.noise_counts = 2.0;
    const Confusion t = run(c, 2);
    std::cout << "hand_size " << hand << "\n" << format(t.hold, "hold phase and free motion");
    expect_mostly_recognised(t.hold, 0.75, 0.6);
  }
}

}  // namespace
}  // namespace teleop
