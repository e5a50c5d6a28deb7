#pragma once
// A SIMULATED labelled data set: a seeded synthetic operator (teleop::synthetic's
// GestureOperator, paper 2's hand model) plays the collection protocol of docs/dataset.md at
// a steady glove rate, and the result is an in-memory Dataset that write_dataset writes as a
// lab's collector would. Pure: the same operator config, protocol and start time give the
// same data set.
//
// The protocol, in this order, each label followed by `rest_samples` of the open hand that no
// label covers:
//   classifier: per gesture, `classifier_repetitions` motions from open to closed,
//               `classifier_samples` glove samples per gesture in all (spread evenly);
//   progress:   per gesture and level 0, 0.2, ..., 1, `progress_repetitions` holds of
//               `hold_samples` samples (one repetition: one drawn variation, then sensor noise);
//   direct:     `direct_pairs` random hand poses, each held for `hold_samples` samples, labelled
//               with the SIMULATED signal mixer's commands for the pose plus its setting noise.

#include <cstdint>
#include <string>

#include "teleop/dataset/dataset.hpp"
#include "teleop/synthetic/synthetic_gesture.hpp"

namespace teleop::dataset {

struct SimulatedProtocol {
  int classifier_repetitions = 15;  // per gesture (the paper: 15)
  int classifier_samples = 800;     // per gesture, over its repetitions (the paper: 800)
  int progress_repetitions = 10;    // holds per gesture and level (the paper: 10 x 6 levels)
  int direct_pairs = 250;           // (the paper: 250)
  int hold_samples = 10;            // glove samples per hold and per direct pair
  int rest_samples = 5;             // unlabelled open-hand samples after each label
  double rate_hz = 100.0;           // glove rate
  double mixer_noise = 0.01;        // the signal mixer's setting noise on the direct labels
};

/// "synthetic-<seed>".
std::string simulated_operator_name(std::uint64_t seed);

/// The data set operator `op` gives playing `protocol`, its first sample received at
/// `start_ns` (CLOCK_REALTIME ns). info: operator simulated_operator_name(op.seed), the hand
/// size, created from start_ns, notes saying it is SIMULATED.
/// @throws teleop::Error on a protocol count below 1 (classifier_samples below
/// 2 x classifier_repetitions, hold_samples below 1, rest_samples below 0, rate not > 0).
Dataset simulate_dataset(const synthetic::GestureOperatorConfig& op,
                         const SimulatedProtocol& protocol, std::int64_t start_ns);

}  // namespace teleop::dataset
