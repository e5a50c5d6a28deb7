#include "teleop/synthetic/synthetic_wrist.hpp"

#include <cmath>
#include <numbers>

namespace teleop::synthetic {

WristSample synthetic_wrist(const SyntheticWristConfig& config, double t_s) {
  const double phase = 2.0 * std::numbers::pi * t_s / config.period_s;
  WristSample s;
  s.position = Eigen::Vector3d(0.0, config.radius_m * std::cos(phase),
                               config.radius_m * std::sin(phase));
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * std::sin(phase),
                                                       Eigen::Vector3d::UnitZ()));
  const double in_cycle = std::fmod(t_s, config.release_every_s);
  s.deadman = in_cycle < config.release_every_s - 1.0;
  return s;
}

}  // namespace teleop::synthetic
