#pragma once
// Paper 2, Appendix A: the direct-mapping baseline. One MLP per finger group maps that
// group's glove angles to its motor commands. Which inputs and outputs each group uses is
// config (docs/mapping.md: a reading this project pins); the model file records them and must agree.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "teleop/gesture/gesture.hpp"
#include "teleop/learning/mlp.hpp"

namespace teleop::gesture {

struct FingerGroup {
  std::string name;
  std::vector<std::size_t> inputs;   // glove angle indices, 0..19
  std::vector<std::size_t> outputs;  // motor indices, 0..11
  bool operator==(const FingerGroup&) const = default;
};
/// thumb, index, middle, ring, little, spread as config/mapping/adapt_manus.yaml says.
const std::vector<FingerGroup>& default_finger_groups();
/// Empty when every output is commanded by exactly one group and every index is in range;
/// else what is wrong.
std::string check_finger_groups(const std::vector<FingerGroup>& groups);

/// The six networks: one model file, kind "direct".
struct DirectModel {
  std::vector<FingerGroup> groups;
  std::vector<learning::Mlp> nets;  // one per group, same order
};
std::string direct_model_text(const DirectModel& m);
/// @throws learning::ModelError naming `file` on a bad file or one whose groups or network
/// sizes do not match.
DirectModel parse_direct_model(std::string text, const std::string& file);
DirectModel load_direct_model(const std::string& path);

class DirectMapping {
 public:
  /// @throws learning::ModelError when the model's groups differ from `groups` (the config).
  DirectMapping(DirectModel model, const std::vector<FingerGroup>& groups,
                const std::string& file = "direct model");
  /// nullopt when `angles` has not 20 values or one is not finite, or a network's output is
  /// not finite for them. Motors saturate to [0, 1].
  [[nodiscard]] std::optional<LearnedResult> map(std::span<const double> angles) const;

 private:
  DirectModel model_;
};

}  // namespace teleop::gesture
