#include "teleop/gesture/direct.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::gesture {
namespace {

constexpr std::string_view kKind = "direct";

std::string list(const std::vector<std::size_t>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

}  // namespace

const std::vector<FingerGroup>& default_finger_groups() {
  static const std::vector<FingerGroup> groups{
      {"thumb", {0, 1, 2, 3}, {0, 1, 2}}, {"index", {5, 6, 7}, {3, 4}},
      {"middle", {9, 10, 11}, {5, 6}},    {"ring", {13, 14, 15}, {7, 8}},
      {"little", {17, 18, 19}, {9, 10}},  {"spread", {4, 8, 12, 16}, {11}},
  };
  return groups;
}

std::string check_finger_groups(const std::vector<FingerGroup>& groups) {
  if (groups.empty()) return "at least one finger group";
  std::array<int, kMotors> commanded{};
  for (const FingerGroup& g : groups) {
    if (g.inputs.size() > kGloveAngles || g.outputs.size() > kMotors) {
      return "group " + g.name + ": at most 20 inputs and 12 outputs";
    }
    if (g.inputs.empty() || g.outputs.empty())
      return "group " + g.name + ": inputs and outputs must not be empty";
    for (const std::size_t i : g.inputs) {
      if (i >= kGloveAngles)
        return "group " + g.name + ": input " + std::to_string(i) + " is not a glove angle 0..19";
    }
    for (const std::size_t o : g.outputs) {
      if (o >= kMotors)
        return "group " + g.name + ": output " + std::to_string(o) + " is not a motor 0..11";
      ++commanded[o];
    }
  }
  for (std::size_t m = 0; m < kMotors; ++m) {
    if (commanded[m] != 1) {
      return "motor " + std::to_string(m) + " is an output of " + std::to_string(commanded[m]) +
             " groups, expected exactly one";
    }
  }
  return {};
}

std::string direct_model_text(const DirectModel& m) {
  learning::ModelWriter w(kKind);
  const long long n[] = {static_cast<long long>(m.groups.size())};
  w.record("groups", std::span<const long long>(n));
  for (std::size_t i = 0; i < m.groups.size(); ++i) {
    const FingerGroup& g = m.groups[i];
    w.record("group", g.name);
    std::vector<long long> in(g.inputs.begin(), g.inputs.end());
    std::vector<long long> out(g.outputs.begin(), g.outputs.end());
    w.record("group_inputs", in);
    w.record("group_outputs", out);
    m.nets[i].write(w);
  }
  return w.finish();
}

DirectModel parse_direct_model(std::string text, const std::string& file) {
  learning::ModelReader r(std::move(text), kKind, file);
  DirectModel m;
  const auto n = r.integers("groups", 1)[0];
  if (n < 1 || n > static_cast<long long>(kMotors)) r.fail("groups: 1..12 finger groups");
  for (long long i = 0; i < n; ++i) {
    FingerGroup g;
    g.name = r.word("group");
    for (const long long v : r.integers("group_inputs", std::string_view::npos)) {
      if (v < 0 || v >= static_cast<long long>(kGloveAngles))
        r.fail("group " + g.name + ": an input out of 0..19");
      g.inputs.push_back(static_cast<std::size_t>(v));
    }
    for (const long long v : r.integers("group_outputs", std::string_view::npos)) {
      if (v < 0 || v >= static_cast<long long>(kMotors))
        r.fail("group " + g.name + ": an output out of 0..11");
      g.outputs.push_back(static_cast<std::size_t>(v));
    }
    learning::Mlp net = learning::Mlp::read(r);
    if (net.inputs() != g.inputs.size() || net.outputs() != g.outputs.size()) {
      r.fail("group " + g.name + ": the network maps " + std::to_string(net.inputs()) + " -> " +
             std::to_string(net.outputs()) + ", the group " + std::to_string(g.inputs.size()) +
             " -> " + std::to_string(g.outputs.size()));
    }
    m.groups.push_back(std::move(g));
    m.nets.push_back(std::move(net));
  }
  r.finish();
  if (const std::string why = check_finger_groups(m.groups); !why.empty()) r.fail(why);
  return m;
}

DirectModel load_direct_model(const std::string& path) {
  return parse_direct_model(learning::read_model_text(path), path);
}

DirectMapping::DirectMapping(DirectModel model, const std::vector<FingerGroup>& groups,
                             const std::string& file)
    : model_(std::move(model)) {
  if (model_.groups.size() != groups.size()) {
    throw learning::ModelError(file, "has " + std::to_string(model_.groups.size()) +
                                         " finger groups, the config " +
                                         std::to_string(groups.size()));
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const FingerGroup& a = model_.groups[i];
    const FingerGroup& b = groups[i];
    if (!(a == b)) {
      throw learning::ModelError(
          file, "finger group " + std::to_string(i) + " is " + a.name + " " + list(a.inputs) +
                    " -> " + list(a.outputs) + ", the config says " + b.name + " " +
                    list(b.inputs) + " -> " + list(b.outputs) + " (retrain with teleop-train)");
    }
  }
}

std::optional<LearnedResult> DirectMapping::map(std::span<const double> angles) const {
  if (angles.size() != kGloveAngles ||
      !std::all_of(angles.begin(), angles.end(), [](double v) { return std::isfinite(v); })) {
    return std::nullopt;
  }
  LearnedResult r;
  double in[kGloveAngles];
  double out[kMotors];
  for (std::size_t i = 0; i < model_.groups.size(); ++i) {
    const FingerGroup& g = model_.groups[i];
    for (std::size_t k = 0; k < g.inputs.size(); ++k) in[k] = angles[g.inputs[k]];
    model_.nets[i].predict(std::span<const double>(in, g.inputs.size()),
                           std::span<double>(out, g.outputs.size()));
    for (std::size_t k = 0; k < g.outputs.size(); ++k) {
      // Finite angles far outside the training range (or a model with huge weights) can
      // overflow to inf - inf: never command NaN, refuse the sample (std::clamp keeps NaN).
      if (!std::isfinite(out[k])) return std::nullopt;
      r.motors[g.outputs[k]] = std::clamp(out[k], 0.0, 1.0);
    }
  }
  return r;
}

}  // namespace teleop::gesture
