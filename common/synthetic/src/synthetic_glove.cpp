#include "teleop/synthetic/synthetic_glove.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace teleop::synthetic {

SyntheticGlove::SyntheticGlove(const SyntheticGloveConfig& config)
    // normal_distribution needs a positive deviation; 0 noise is then a deviation of 1e-12.
    : config_(config), rng_(config.seed), noise_(0.0, std::max(config.noise_counts, 1e-12)) {}

std::vector<double> SyntheticGlove::sample(double t_s) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double w = two_pi / config_.period_s;
  // Closure of a finger in [0, 1]: a smooth wave, each finger a little behind the previous.
  const auto closure = [&](double lag) { return 0.5 - 0.5 * std::cos(w * t_s - lag); };
  const auto counts = [&](double u) {
    const double v = config_.low_counts + u * (config_.high_counts - config_.low_counts);
    return std::clamp(v + noise_(rng_), 0.0, 255.0);
  };
  std::vector<double> raw(22, 0.0);
  const double thumb = closure(0.0);
  const double index = closure(0.3);
  const double middle = closure(0.6);
  const double ring = closure(0.9);
  const double little = closure(1.2);
  const double spread = 0.5 + 0.4 * std::sin(0.5 * w * t_s);  // slower spreading motion
  raw[0] = counts(thumb);                  // thumb rotation (a)
  raw[1] = counts(thumb);                  // thumb MCP (b)
  raw[2] = counts(0.5 + 0.45 * std::sin(0.25 * w * t_s));  // thumb roll, sweeps past 0.5
  raw[3] = counts(thumb);                  // thumb-index abduction
  raw[4] = counts(thumb);                  // thumb medium
  raw[5] = counts(0.8 * thumb);            // thumb distal
  raw[6] = counts(index);
  raw[7] = counts(index);
  raw[8] = counts(0.8 * index);
  raw[9] = counts(spread);                 // index-middle abduction
  raw[10] = counts(middle);
  raw[11] = counts(middle);
  raw[12] = counts(0.8 * middle);
  raw[13] = counts(spread);                // middle-ring abduction
  raw[14] = counts(ring);
  raw[15] = counts(ring);
  raw[16] = counts(0.8 * ring);
  raw[17] = counts(spread);                // ring-little abduction
  raw[18] = counts(little);
  raw[19] = counts(little);
  raw[20] = counts(0.8 * little);
  raw[21] = counts(0.5);                   // wrist sensor, unused by the mapping
  return raw;
}

}  // namespace teleop::synthetic
