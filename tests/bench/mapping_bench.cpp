// Per-sample cost of paper 1's mappings on the synthetic operator's samples (free motion and
// the nine grasps): joint-space only, the fuzzy recogniser alone, and HybridMapping::step for
// each --mapping kind and switch option. Goal (issue 4): hybrid <= 1 us per sample.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "teleop/mapping/fuzzy.hpp"
#include "teleop/mapping/hybrid.hpp"
#include "teleop/mapping/joint_space.hpp"
#include "teleop/synthetic/synthetic_glove.hpp"

namespace {

using namespace teleop;

constexpr std::int64_t kDtNs = 10'000'000;  // a 100 Hz glove

/// One script cycle of the synthetic operator: free motion and every grasp.
const std::vector<std::vector<double>>& session() {
  static const std::vector<std::vector<double>> samples = [] {
    synthetic::SyntheticGlove glove(synthetic::SyntheticGloveConfig{});
    std::vector<std::vector<double>> out;
    const auto n = static_cast<std::size_t>(glove.cycle_s() * 100.0);
    for (std::size_t i = 0; i < n; ++i) out.push_back(glove.sample(static_cast<double>(i) * 0.01));
    return out;
  }();
  return samples;
}

void BM_JointSpaceMapping(benchmark::State& state) {
  const auto& samples = session();
  const mapping::JointSpaceConfig config;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mapping::joint_space_mapping(samples[i], config));
    i = (i + 1) % samples.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_JointSpaceMapping);

void BM_FuzzyRecognition(benchmark::State& state) {
  const auto& samples = session();
  const mapping::JointSpaceConfig js;
  const mapping::FuzzyConfig fuzzy;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto g = mapping::normalise_glove(samples[i], js);
    benchmark::DoNotOptimize(mapping::recognise(*g, fuzzy));
    i = (i + 1) % samples.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FuzzyRecognition);

void run_step(benchmark::State& state, mapping::MappingKind kind, const mapping::HybridConfig& h) {
  const auto& samples = session();
  mapping::HybridMapping m(kind, mapping::JointSpaceConfig{}, mapping::FuzzyConfig{},
                           mapping::PoseConfig{}, h);
  std::size_t i = 0;
  std::int64_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.step(samples[i], t));
    i = (i + 1) % samples.size();
    t += kDtNs;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_StepJoint(benchmark::State& state) {
  run_step(state, mapping::MappingKind::kJoint, {});
}
BENCHMARK(BM_StepJoint);

void BM_StepFuzzy(benchmark::State& state) {
  run_step(state, mapping::MappingKind::kFuzzy, {});
}
BENCHMARK(BM_StepFuzzy);

void BM_StepHybridStateless(benchmark::State& state) {
  run_step(state, mapping::MappingKind::kHybrid, {});
}
BENCHMARK(BM_StepHybridStateless);

void BM_StepHybridLatchedBlendedRateLimited(benchmark::State& state) {
  mapping::HybridConfig h;
  h.mode = mapping::SwitchMode::kLatched;
  h.blend_s = 0.2;
  h.max_joint_speed_rad_s = 3.0;
  run_step(state, mapping::MappingKind::kHybrid, h);
}
BENCHMARK(BM_StepHybridLatchedBlendedRateLimited);

}  // namespace
