// Forward kinematics and Jacobian of the FR3 (modified DH) and the TX90 (standard DH)
// against poses known from their manufacturers' figures and from their geometry.

#include "teleop/kinematics/arm_model.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "teleop/kinematics/models.hpp"

namespace teleop::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol) << actual.transpose();
  EXPECT_NEAR(actual.y(), expected.y(), tol) << actual.transpose();
  EXPECT_NEAR(actual.z(), expected.z(), tol) << actual.transpose();
}

Eigen::VectorXd random_q(const ArmModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.limits[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(l.q_min, l.q_max)(rng);
  }
  return q;
}

TEST(Fr3ForwardKinematics, ZeroConfigurationPutsTheFlangeAboveJointOneFacingDown) {
  // All joints 0: the arm upright, the flange 0.088 m ahead at 0.333 + 0.316 + 0.384 - 0.107.
  const Eigen::Isometry3d t = forward_kinematics(franka_fr3(), Eigen::VectorXd::Zero(7));
  expect_near(t.translation(), {0.088, 0.0, 0.926}, 1e-12);
  EXPECT_TRUE(t.linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12));
}

TEST(Fr3ForwardKinematics, ReadyPoseMatchesFrankasFigure) {
  // Franka's "ready" pose: the flange at (0.307, 0, 0.590) m (0.487 m at the hand's TCP,
  // 0.1034 m below), pointing down, turned 45 degrees about z.
  const Eigen::Isometry3d t = forward_kinematics(franka_fr3(), franka_fr3_home());
  expect_near(t.translation(), {0.3069, 0.0, 0.5903}, 2e-4);
  EXPECT_NEAR(t.linear()(2, 2), -1.0, 1e-12);
  EXPECT_NEAR(std::atan2(t.linear()(1, 0), t.linear()(0, 0)), -kPi / 4, 1e-12);
}

TEST(Fr3ForwardKinematics, JointSevenTurnsTheFlangeAboutItsOwnAxis) {
  std::mt19937 rng(42);
  const ArmModel m = franka_fr3();
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = random_q(m, rng);
    const Eigen::Isometry3d a = forward_kinematics(m, q);
    q[6] = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
    const Eigen::Isometry3d b = forward_kinematics(m, q);
    expect_near(b.translation(), a.translation(), 1e-12);
    expect_near(b.linear().col(2), a.linear().col(2), 1e-12);
  }
}

TEST(Tx90ForwardKinematics, ZeroConfigurationIsTheArmUpright) {
  // Staeubli's zero: 0.478 + 0.425 + 0.425 + 0.1 m up, 50 mm shoulder and elbow offsets.
  const Eigen::Isometry3d t = forward_kinematics(staubli_tx90(), Eigen::VectorXd::Zero(6));
  expect_near(t.translation(), {0.05, 0.05, 1.428}, 1e-12);
  EXPECT_TRUE(t.linear().isIdentity(1e-12));
}

TEST(Tx90ForwardKinematics, ArmStretchedForwardReachesOneMetre) {
  // J2 at 90 degrees lays the straight arm forward: the data sheet's 1000 mm reach at the
  // flange (50 mm offset + 425 + 425 + 100) at the shoulder's height.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[1] = kPi / 2;
  const Eigen::Isometry3d t = forward_kinematics(staubli_tx90(), q);
  expect_near(t.translation(), {1.0, 0.05, 0.478}, 1e-12);
}

TEST(Tx90ForwardKinematics, HomeHasTheForearmLevelAndTheFlangeDown) {
  const Eigen::Isometry3d t = forward_kinematics(staubli_tx90(), staubli_tx90_home());
  expect_near(t.translation(), {0.475, 0.05, 0.803}, 1e-12);
  EXPECT_NEAR(t.linear()(2, 2), -1.0, 1e-12);
}

TEST(Tx90ForwardKinematics, WristCentreDoesNotDependOnTheWristJoints) {
  std::mt19937 rng(7);
  const ArmModel m = staubli_tx90();
  const auto centre = [&](const Eigen::VectorXd& q) {
    const Eigen::Isometry3d t = forward_kinematics(m, q);
    return Eigen::Vector3d(t.translation() - 0.1 * t.linear().col(2));
  };
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = random_q(m, rng);
    const Eigen::Vector3d c = centre(q);
    const Eigen::VectorXd other = random_q(m, rng);
    q.tail<3>() = other.tail<3>();
    expect_near(centre(q), c, 1e-12);
  }
}

class JacobianOf : public ::testing::TestWithParam<const char*> {
 protected:
  ArmModel model() const {
    return std::string(GetParam()) == "fr3" ? franka_fr3() : staubli_tx90();
  }
};

TEST_P(JacobianOf, MatchesFiniteDifferencesOfForwardKinematics) {
  const ArmModel m = model();
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    const auto j = jacobian(m, q);
    const Eigen::Isometry3d t = forward_kinematics(m, q);
    for (int i = 0; i < m.dof(); ++i) {
      Eigen::VectorXd dq = q;
      const double h = 1e-7;
      dq[i] += h;
      const Eigen::Matrix<double, 6, 1> numeric = pose_error(t, forward_kinematics(m, dq)) / h;
      EXPECT_LT((numeric - j.col(i)).norm(), 1e-6) << "joint " << i;
    }
  }
}

TEST_P(JacobianOf, ManipulabilityIsZeroUprightAndPositiveAtHome) {
  const ArmModel m = model();
  const Eigen::VectorXd home = m.dof() == 7 ? franka_fr3_home() : staubli_tx90_home();
  EXPECT_LT(manipulability(jacobian(m, Eigen::VectorXd::Zero(m.dof()))), 1e-9);
  EXPECT_GT(manipulability(jacobian(m, home)), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Arms, JacobianOf, ::testing::Values("fr3", "tx90"));

TEST(PoseError, IsZeroOnTheTargetAndAxisAngleOtherwise) {
  const Eigen::Isometry3d a =
      Eigen::Translation3d(0.1, 0.2, 0.3) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX());
  EXPECT_LT(pose_error(a, a).norm(), 1e-12);
  const Eigen::Isometry3d b =
      Eigen::Translation3d(0.1, 0.2, 0.5) *
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * a.linear());
  const Eigen::Matrix<double, 6, 1> e = pose_error(a, b);
  expect_near(e.head<3>(), {0.0, 0.0, 0.2}, 1e-12);
  expect_near(e.tail<3>(), {0.0, 0.0, 0.3}, 1e-12);
}

// A wrong-sized q is the caller's bug: it aborts with the check's text in every build, the
// -DNDEBUG one included (it was an assert, compiled out there, and read past the vector).
TEST(ArmModelDeathTest, WrongSizedJointVectorAbortsNamingTheFunction) {
  EXPECT_DEATH(forward_kinematics(franka_fr3(), Eigen::VectorXd::Zero(6)),
               "arm_model\\.cpp:[0-9]+: demand failed: .*forward_kinematics: q has one entry");
  EXPECT_DEATH(jacobian(franka_fr3(), Eigen::VectorXd::Zero(8)),
               "arm_model\\.cpp:[0-9]+: demand failed: .*jacobian: q has one entry");
}

}  // namespace
}  // namespace teleop::kinematics
