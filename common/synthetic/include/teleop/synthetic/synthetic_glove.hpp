#pragma once
// A scripted, seeded operator wearing a 22-channel CyberGlove. The script repeats one cycle:
// free motion (flexion waves with per-finger phase, spreading and closing the fingers, thumb
// roll), then each of paper 1's nine grasp types in GT order, each shaped from a relaxed
// hand, closed, held, opened and relaxed again. Every repetition varies the grasp postures a
// little; sensor noise and the operator's hand size act on every sample. Each sample says
// what the operator performs (GT 0 for free motion, 1..9 for a grasp).
// Deterministic for a given seed and sequence of times.

#include <cstdint>
#include <random>
#include <vector>

namespace teleop::synthetic {

struct SyntheticGloveConfig {
  std::uint64_t seed = 42;
  double period_s = 4.0;       // one open-close cycle of the free motion, s
  double noise_counts = 1.0;   // standard deviation of sensor noise, raw counts
  double low_counts = 30.0;    // free motion: sensor value of a fully extended joint, counts
  double high_counts = 220.0;  // free motion: sensor value of a fully flexed joint, counts
  /// The operator's hand size relative to the nominal one, in [0.85, 1.15]. A smaller hand
  /// fills less of the glove, so its flexion sensors never read fully straight; a larger one
  /// stretches them straighter; a curled finger saturates them either way:
  /// reading' = 1 - (1 - reading) hand_size, per flexion sensor, readings in [0, 1].
  double hand_size = 1.0;
  double free_motion_s = 8.0;  // free motion at the start of every cycle, s
  double grasp_s = 4.0;        // one grasp: shape 1/8, close 1/4, hold 1/4, open 1/4, relax 1/8
  bool grasps = true;          // false: free motion only
};

/// What the operator is doing at a moment of the script.
enum class SyntheticPhase {
  kFree,   // free motion (performed GT 0)
  kShape,  // forming the grasp's hand shape from a relaxed hand
  kClose,  // closing the grasp (Algorithm 5's k rising)
  kHold,   // holding it closed
  kOpen,   // opening it again
  kRelax,  // back to a relaxed hand
};

struct SyntheticGloveSample {
  std::vector<double> raw;  // the 22 raw counts, 0..255
  int performed = 0;        // GT: 0 free motion, 1..9 the grasp being performed
  SyntheticPhase phase = SyntheticPhase::kFree;
  int repetition = 0;  // which cycle of the script, from 0
};

class SyntheticGlove {
 public:
  explicit SyntheticGlove(const SyntheticGloveConfig& config);
  /// The 22 raw counts (0..255) the glove reads at `t_s` seconds into the session.
  std::vector<double> sample(double t_s);
  /// The same sample with what the operator performs at `t_s`.
  SyntheticGloveSample labelled_sample(double t_s);
  /// One cycle of the script (free motion and the nine grasps), s.
  double cycle_s() const;

 private:
  SyntheticGloveConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace teleop::synthetic
