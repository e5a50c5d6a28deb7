#include "teleop/collect/collector.hpp"

#include <cmath>
#include <random>
#include <utility>

#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"

namespace teleop::collect {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

void check_count(const char* name, int v) {
  if (v < 0 || v > 100000) {
    throw Error(std::string("protocol: ") + name + ": got " + std::to_string(v) +
                ", expected a count in [0, 100000]");
  }
}

void check_length(const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0 || v > 600.0) {
    throw Error(std::string("protocol: ") + name + ": got " + format_double(v) +
                ", expected a length in (0, 600] s");
  }
}

// The motors of each finger group (kGroupNames), ADAPT order (docs/hands.md).
constexpr std::array<std::array<int, 3>, 6> kGroupMotors{
    {{0, 1, 2}, {3, 4, -1}, {5, 6, -1}, {7, 8, -1}, {9, 10, -1}, {11, -1, -1}}};

}  // namespace

void validate(const ProtocolConfig& c) {
  check_count("classifier_repetitions", c.classifier_repetitions);
  check_count("progress_repetitions", c.progress_repetitions);
  check_count("direct_pairs", c.direct_pairs);
  if (c.classifier_repetitions + c.progress_repetitions + c.direct_pairs == 0) {
    throw Error("protocol: every count is 0: there is nothing to collect");
  }
  check_length("prepare_s", c.prepare_s);
  check_length("move_s", c.move_s);
  check_length("settle_s", c.settle_s);
  check_length("hold_s", c.hold_s);
  check_length("match_s", c.match_s);
}

std::vector<Step> make_protocol(const ProtocolConfig& c) {
  validate(c);
  std::vector<Step> steps;
  for (int g = 1; g <= dataset::kGestures; ++g) {
    for (int r = 1; r <= c.classifier_repetitions; ++r) {
      Step s;
      s.kind = Kind::kClassifier;
      s.gesture = g;
      s.repetition = r;
      steps.push_back(s);
    }
  }
  for (int g = 1; g <= dataset::kGestures; ++g) {
    for (int r = 1; r <= c.progress_repetitions; ++r) {
      for (const double level : dataset::kLevels) {
        Step s;
        s.kind = Kind::kProgress;
        s.gesture = g;
        s.level = level;
        s.repetition = r;
        steps.push_back(s);
      }
    }
  }
  std::mt19937_64 rng(c.seed);
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  Motors setting{};  // the hand starts open
  for (int k = 0; k < c.direct_pairs; ++k) {
    const int group = k % static_cast<int>(kGroupNames.size());
    for (const int m : kGroupMotors[static_cast<std::size_t>(group)]) {
      // Rounded to 0.01: a setting the operator reads off the screen as it is.
      if (m >= 0) setting[static_cast<std::size_t>(m)] = std::round(uniform() * 100.0) / 100.0;
    }
    Step s;
    s.kind = Kind::kDirect;
    s.repetition = k + 1;
    s.motors = setting;
    s.group = group;
    steps.push_back(s);
  }
  return steps;
}

double planned_s(const ProtocolConfig& c) {
  double s = 0.0;
  for (const Step& step : make_protocol(c)) {
    switch (step.kind) {
      case Kind::kClassifier: s += c.prepare_s + c.move_s; break;
      case Kind::kProgress: s += c.settle_s + c.hold_s; break;
      case Kind::kDirect: s += c.match_s + c.hold_s; break;
    }
  }
  return s;
}

std::string_view gesture_name(int gesture) {
  switch (gesture) {
    case 1: return "power";
    case 2: return "semi-power";
    case 3: return "precision";
    default: return "none";
  }
}

std::string_view phase_name(Phase p) {
  switch (p) {
    case Phase::kPrepare: return "prepare";
    case Phase::kMove: return "move";
    case Phase::kSettle: return "settle";
    case Phase::kHold: return "hold";
    case Phase::kMatch: return "match";
    case Phase::kPaused: return "paused";
    case Phase::kDone: return "done";
  }
  return "unknown";
}

Collector::Collector(const ProtocolConfig& config, double stall_s, std::int64_t now_ns)
    : config_(config), steps_(make_protocol(config)) {
  if (!std::isfinite(stall_s) || stall_s <= 0.0 || stall_s > 60.0) {
    throw Error("collector: stall_s: got " + format_double(stall_s) + ", expected (0, 60] s");
  }
  stall_ns_ = to_ns(stall_s);
  // Nothing starts before the first glove sample: the protocol waits for the glove.
  pause(now_ns, "waiting for the first glove sample (teleop/glove)", NoticeLevel::kInfo);
  stalled_ = true;
  last_sample_ns_ = now_ns - stall_ns_;
}

double Collector::length_s(Phase p) const {
  switch (p) {
    case Phase::kPrepare: return config_.prepare_s;
    case Phase::kMove: return config_.move_s;
    case Phase::kSettle: return config_.settle_s;
    case Phase::kHold: return config_.hold_s;
    case Phase::kMatch: return config_.match_s;
    case Phase::kPaused:
    case Phase::kDone: return 0.0;
  }
  return 0.0;
}

bool Collector::labelled(Phase p) const {
  if (done()) return false;
  return steps_[step_].kind == Kind::kClassifier ? p == Phase::kMove : p == Phase::kHold;
}

void Collector::enter(Phase p, std::int64_t now_ns) {
  phase_ = p;
  phase_start_ns_ = now_ns;
  first_seq_.reset();
  last_seq_.reset();
  window_samples_ = 0;
}

void Collector::start_step(std::int64_t now_ns) {
  if (done()) {
    enter(Phase::kDone, now_ns);
    return;
  }
  switch (steps_[step_].kind) {
    case Kind::kClassifier: enter(Phase::kPrepare, now_ns); break;
    case Kind::kProgress: enter(Phase::kSettle, now_ns); break;
    case Kind::kDirect: enter(Phase::kMatch, now_ns); break;
  }
}

void Collector::finish_labelled(std::int64_t now_ns) {
  const Step& s = steps_[step_];
  const std::size_t needed = s.kind == Kind::kClassifier ? 2 : 1;
  if (window_samples_ < needed || !first_seq_ || !last_seq_) {
    notice_ = "step " + std::to_string(step_ + 1) + ": " + std::to_string(window_samples_) +
              " glove samples in the " + std::string(phase_name(phase_)) + ", expected at least " +
              std::to_string(needed) + ": played again";
    notice_level_ = NoticeLevel::kWarning;
    ++replays_;
    start_step(now_ns);
    return;
  }
  Label l;
  l.kind = s.kind;
  l.gesture = s.gesture;
  l.level = s.level;
  l.repetition = s.repetition;
  l.first_seq = *first_seq_;
  l.last_seq = *last_seq_;
  if (s.kind == Kind::kDirect) l.motors = s.motors;
  labels_.push_back(l);
  notice_.clear();
  ++step_;
  start_step(now_ns);
}

bool Collector::tick(std::int64_t now_ns) {
  if (done()) return false;
  if (paused_) {
    // A stall pause ends by itself once samples come again: the step starts over.
    if (phase_ == Phase::kPaused && stalled_ && now_ns - last_sample_ns_ < stall_ns_) {
      paused_ = false;
      stalled_ = false;
      notice_ = started_ ? "glove samples again: step " + std::to_string(step_ + 1) + " starts over"
                         : "";
      notice_level_ = NoticeLevel::kInfo;
      started_ = true;
      start_step(now_ns);
      return true;
    }
    return false;
  }
  if (now_ns - last_sample_ns_ >= stall_ns_) {
    pause(now_ns, "no glove sample for " +
                      format_double(static_cast<double>(now_ns - last_sample_ns_) / kNsPerS) +
                      " s: paused until the glove publishes again");
    stalled_ = true;
    return true;
  }
  bool changed = false;
  // Several phases may end in one tick after a long gap between ticks; each is played whole
  // from the moment it starts (a phase is never shortened by a late tick).
  while (!done() && now_ns - phase_start_ns_ >= to_ns(length_s(phase_))) {
    changed = true;
    if (labelled(phase_)) {
      finish_labelled(now_ns);
    } else if (phase_ == Phase::kPrepare) {
      enter(Phase::kMove, now_ns);
    } else {  // settle or match: the hold follows
      enter(Phase::kHold, now_ns);
    }
  }
  return changed;
}

void Collector::on_sample(std::uint64_t seq, std::int64_t now_ns) {
  last_sample_ns_ = now_ns;
  if (paused_ || done() || !labelled(phase_)) return;
  if (!first_seq_) first_seq_ = seq;
  last_seq_ = seq;
  ++window_samples_;
}

void Collector::confirm(std::int64_t now_ns) {
  if (!paused_ && !done() && phase_ == Phase::kMatch) enter(Phase::kHold, now_ns);
}

void Collector::pause(std::int64_t now_ns, std::string why, NoticeLevel level) {
  if (done()) return;
  paused_ = true;
  stalled_ = false;
  notice_ = std::move(why);
  notice_level_ = level;
  enter(Phase::kPaused, now_ns);
}

void Collector::toggle_pause(std::int64_t now_ns) {
  if (done()) return;
  if (paused_) {
    paused_ = false;
    stalled_ = false;
    last_sample_ns_ = now_ns;  // the stall clock starts again
    notice_ = "resumed: step " + std::to_string(step_ + 1) + " starts over";
    notice_level_ = NoticeLevel::kWarning;  // as the operator's pause was
    start_step(now_ns);
  } else {
    pause(now_ns, "paused (space resumes; the step starts over)");
  }
}

void Collector::redo(std::int64_t now_ns) {
  // Inside a step (past its first phase) the step restarts; at the start of a step the last
  // label is dropped and its step played again.
  const bool at_step_start =
      paused_ || done() ||
      (phase_ == Phase::kPrepare || (phase_ == Phase::kSettle && steps_[step_].kind == Kind::kProgress) ||
       (phase_ == Phase::kMatch && steps_[step_].kind == Kind::kDirect));
  if (at_step_start && !labels_.empty() && step_ > 0) {
    labels_.pop_back();
    --step_;
    notice_ = "redo: step " + std::to_string(step_ + 1) + " again (its label dropped)";
  } else {
    notice_ = "redo: step " + std::to_string(step_ + 1) + " starts over";
  }
  notice_level_ = NoticeLevel::kInfo;
  ++redos_;
  paused_ = false;
  stalled_ = false;
  last_sample_ns_ = now_ns;
  start_step(now_ns);
}

Prompt Collector::prompt(std::int64_t now_ns) const {
  Prompt p;
  p.step = step_;
  p.steps = steps_.size();
  p.what = done() ? nullptr : &steps_[step_];
  p.phase = done() ? Phase::kDone : phase_;
  p.phase_s = length_s(p.phase);
  p.phase_elapsed_s = static_cast<double>(now_ns - phase_start_ns_) / kNsPerS;
  p.notice = notice_;
  p.notice_level = notice_level_;
  return p;
}

}  // namespace teleop::collect
