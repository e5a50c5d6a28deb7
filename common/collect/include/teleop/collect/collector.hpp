#pragma once
// Paper 2's guided data collection (docs/dataset.md, "Collecting"): the protocol an operator
// plays for teleop-collect, and the state machine that turns the glove samples received
// during each prompt into the labels of a data set. Pure: time is given by the caller
// (CLOCK_MONOTONIC ns), samples by their glove seq, and nothing here reads a clock or a file.
//
// The protocol, in this order (the paper's sizes are the defaults):
//   classifier  per gesture, `classifier_repetitions` motions: PREPARE (open the hand, not
//               labelled), MOVE (close it in the gesture: the label);
//   progress    per gesture, `progress_repetitions` rounds of the six levels 0, 0.2, ..., 1:
//               SETTLE (go to the level, keep still: not labelled), HOLD (the label);
//   direct      `direct_pairs` motor settings: each step moves one finger group of the hand
//               (thumb, index, middle, ring, little, spread, in turn) to a new random setting
//               and keeps the others, so the hand goes through whole-hand poses one finger
//               group at a time; MATCH (the operator matches the hand with the finger and
//               confirms, or the match time runs out: not labelled), HOLD (the label).
//
// A label covers the glove samples received during its labelled phase (their seq range);
// a labelled phase with too few samples (a classifier motion needs 2, a hold 1) is played
// again. Pause, resume and redo (drop the last label and play its step again) come from the
// operator's keys; the collection pauses by itself when no glove sample has come for
// `stall_s`, and waits for the first glove sample before its first step.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/dataset/dataset.hpp"

namespace teleop::collect {

using dataset::Kind;
using dataset::Label;
using dataset::Motors;

struct ProtocolConfig {
  int classifier_repetitions = 15;  // motions per gesture (the paper: 15)
  int progress_repetitions = 10;    // rounds of the six levels per gesture (the paper: 10)
  int direct_pairs = 250;           // motor settings matched (the paper: 250)
  std::uint64_t seed = 1;           // of the direct steps' motor settings
  // Phase lengths, s.
  double prepare_s = 1.5;  // before a classifier motion: open the hand
  double move_s = 2.0;     // a classifier motion, open to closed
  double settle_s = 1.5;   // reaching a progress level (or the matched pose) before the hold
  double hold_s = 1.0;     // a labelled hold
  double match_s = 5.0;    // longest time to match a direct setting (confirming ends it early)
};

/// @throws teleop::Error naming the field when a count is below 0 (or all are 0), a phase
/// length is not finite or not in (0, 600] s.
void validate(const ProtocolConfig& c);

/// One step of the protocol.
struct Step {
  Kind kind = Kind::kClassifier;
  int gesture = 0;     // 1..3; 0 for direct
  double level = 0.0;  // progress: one of dataset::kLevels
  int repetition = 0;  // from 1, per gesture (classifier), per gesture and level (progress)
  Motors motors{};     // direct: the hand's setting to match; otherwise all 0 (open)
  int group = -1;      // direct: the finger group this step moved (kGroupNames); -1 otherwise
};

/// The finger groups of the ADAPT's 12 motors, as the direct steps move them.
inline constexpr std::array<std::string_view, 6> kGroupNames{"thumb", "index", "middle",
                                                            "ring",  "little", "spread"};

/// The steps of `c`, in order. Deterministic for a config.
std::vector<Step> make_protocol(const ProtocolConfig& c);

/// The protocol's length when every phase runs its planned time (a match confirmed early
/// makes it shorter), s.
double planned_s(const ProtocolConfig& c);

/// "power", "semi-power", "precision".
std::string_view gesture_name(int gesture);

enum class Phase { kPrepare, kMove, kSettle, kHold, kMatch, kPaused, kDone };
/// "prepare", "move", ...
std::string_view phase_name(Phase p);

/// How a notice is logged where no terminal shows it: kInfo for the protocol's course
/// (waiting for the glove, its samples again, a redo), kWarning for what went wrong or
/// stopped the protocol (a stall, a pause, a step played again, a sample not recorded).
enum class NoticeLevel { kInfo, kWarning };

/// What the operator is asked to do now.
struct Prompt {
  std::size_t step = 0;  // index in the protocol (steps() when done)
  std::size_t steps = 0;
  const Step* what = nullptr;  // nullptr when done
  Phase phase = Phase::kDone;
  double phase_s = 0.0;          // the phase's planned length, s
  double phase_elapsed_s = 0.0;  // s
  std::string notice;            // why it paused, why a step is played again; "" if nothing
  NoticeLevel notice_level = NoticeLevel::kInfo;  // of `notice`
};

class Collector {
 public:
  /// @throws teleop::Error on an invalid config (validate) or `stall_s` not in (0, 60].
  Collector(const ProtocolConfig& config, double stall_s, std::int64_t now_ns);

  /// Advances the phases to `now_ns` (non-decreasing). Returns true when the phase or step
  /// changed.
  bool tick(std::int64_t now_ns);
  /// A glove sample (seq strictly above every earlier one: the caller checks) received at
  /// `now_ns`. It belongs to the label of the phase in effect.
  void on_sample(std::uint64_t seq, std::int64_t now_ns);

  /// The operator's keys.
  void confirm(std::int64_t now_ns);  // in MATCH: matched, go to HOLD
  void toggle_pause(std::int64_t now_ns);
  /// Drops the last label and plays its step again (or, in a step's labelled phase or
  /// after it started, restarts the step); resumes when paused.
  void redo(std::int64_t now_ns);
  /// Pauses with `why` shown (e.g. a glove sample that could not be recorded) at `level`.
  void pause(std::int64_t now_ns, std::string why, NoticeLevel level = NoticeLevel::kWarning);

  Prompt prompt(std::int64_t now_ns) const;
  bool done() const { return step_ >= steps_.size(); }
  bool paused() const { return paused_; }
  const std::vector<Step>& steps() const { return steps_; }
  /// The labels of the steps completed, in protocol order.
  const std::vector<Label>& labels() const { return labels_; }
  /// Labelled phases played again for too few samples, and redos asked for.
  std::size_t replays() const { return replays_; }
  std::size_t redos() const { return redos_; }

 private:
  void enter(Phase p, std::int64_t now_ns);
  void start_step(std::int64_t now_ns);
  bool labelled(Phase p) const;
  void finish_labelled(std::int64_t now_ns);
  double length_s(Phase p) const;

  ProtocolConfig config_;
  std::int64_t stall_ns_;
  std::vector<Step> steps_;
  std::size_t step_ = 0;
  Phase phase_ = Phase::kPrepare;
  std::int64_t phase_start_ns_ = 0;
  bool paused_ = false;
  bool stalled_ = false;  // paused because no glove sample came: resumes by itself
  bool started_ = false;  // the first glove sample came
  std::string notice_;
  NoticeLevel notice_level_ = NoticeLevel::kInfo;
  std::optional<std::uint64_t> first_seq_, last_seq_;
  std::size_t window_samples_ = 0;
  std::int64_t last_sample_ns_ = 0;
  std::vector<Label> labels_;
  std::size_t replays_ = 0, redos_ = 0;
};

}  // namespace teleop::collect
