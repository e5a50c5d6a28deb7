#include "teleop/collect/collect_loop.hpp"

#include <algorithm>

#include "teleop/core/format.hpp"

namespace teleop::collect {

std::string step_title(const Step& s, const ProtocolConfig& c) {
  switch (s.kind) {
    case dataset::Kind::kClassifier:
      return "classifier " + std::string(gesture_name(s.gesture)) + " motion " +
             std::to_string(s.repetition) + "/" + std::to_string(c.classifier_repetitions);
    case dataset::Kind::kProgress:
      return "progress " + std::string(gesture_name(s.gesture)) + " level " +
             format_double(s.level) + " round " + std::to_string(s.repetition) + "/" +
             std::to_string(c.progress_repetitions);
    case dataset::Kind::kDirect:
      return "direct pair " + std::to_string(s.repetition) + "/" + std::to_string(c.direct_pairs) +
             " (" + std::string(kGroupNames[static_cast<std::size_t>(std::max(0, s.group))]) +
             ")";
  }
  return "";
}

CollectLoop::CollectLoop(const LoopTimings& timings, const ProtocolConfig& protocol, bool hand,
                         bool terminal, std::int64_t now_ns)
    : timings_(timings),
      protocol_(protocol),
      hand_(hand),
      terminal_(terminal),
      next_flush_(now_ns + timings.flush_period_ns) {}

LoopActions CollectLoop::step(const LoopInput& in) {
  const Prompt& p = *in.prompt;
  const std::int64_t now = in.now_ns;
  LoopActions a;
  if (in.changed || now >= next_prompt_) {
    a.publish_prompt = true;
    next_prompt_ = now + timings_.prompt_period_ns;
  }
  if (hand_ && now >= next_command_) {
    a.publish_command = true;
    a.command_dt_s = static_cast<double>(timings_.command_period_ns) * 1e-9;
    next_command_ = now + timings_.command_period_ns;
  }
  if (in.labels != labels_written_) {
    a.write_labels = true;
    labels_written_ = in.labels;
  }
  const bool another_came = in.prompt_writers > 1 && in.prompt_writers > last_prompt_writers_;
  last_prompt_writers_ = in.prompt_writers;
  if (another_came || now >= next_flush_) {
    if (now >= next_flush_) {
      a.flush = true;
      next_flush_ = now + timings_.flush_period_ns;
    }
    if (in.prompt_writers > 1) a.other_collectors = in.prompt_writers - 1;
  }
  if (terminal_ && (in.changed || now >= next_draw_)) {
    a.draw = true;
    next_draw_ = now + timings_.draw_period_ns;
  } else if (!terminal_ && p.step != last_step_) {
    if (p.what != nullptr) {
      a.log.push_back({NoticeLevel::kInfo, "[" + std::to_string(p.step + 1) + "/" +
                                               std::to_string(p.steps) + "] " +
                                               step_title(*p.what, protocol_) +
                                               (p.notice.empty() ? "" : " (" + p.notice + ")")});
    }
    last_step_ = p.step;
  }
  if (!terminal_ && p.notice != last_notice_) {
    if (!p.notice.empty()) a.log.push_back({p.notice_level, p.notice});
    last_notice_ = p.notice;
  }
  a.done = p.phase == Phase::kDone;
  return a;
}

}  // namespace teleop::collect
