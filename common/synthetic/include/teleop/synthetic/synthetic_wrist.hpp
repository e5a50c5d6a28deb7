#pragma once
// A scripted operator wrist: a slow circle with a gentle wrist rotation, holding the dead-man
// switch except for one second in every `release_every_s` seconds. Deterministic.

#include <Eigen/Geometry>

namespace teleop::synthetic {

struct SyntheticWristConfig {
  double radius_m = 0.10;        // circle radius, m
  double period_s = 8.0;         // one circle, s
  double release_every_s = 5.0;  // the switch is released for 1 s in every this many s
};

struct WristSample {
  Eigen::Vector3d position;        // m, tracker frame
  Eigen::Quaterniond orientation;  // unit
  bool deadman;
};

WristSample synthetic_wrist(const SyntheticWristConfig& config, double t_s);

}  // namespace teleop::synthetic
