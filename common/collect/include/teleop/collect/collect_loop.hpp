#pragma once
// teleop-collect's loop (docs/dataset.md, "Collecting"), as a pure core: what the component
// does on each pass, from the collector's prompt and the time. The component waits (for a
// key or 10 ms), asks the Collector for its prompt, hands it here with the time of its
// injected clock (CLOCK_MONOTONIC ns), and carries out the actions; this class holds the
// loop's timers and remembers what it last said, and reads no clock, file or DDS entity.
//
// Per pass, in this order:
//   prompt    published when the prompt changed, and at least every prompt_period (25 Hz:
//             within the prompt writers' offered deadline);
//   command   with a hand, a hand command every command_period (its dt is that period);
//   labels    written whenever the collector holds a label more or fewer than last written;
//   flush     the session reaches the disk every flush_period;
//   another   more than one writer on teleop/collect/prompt (this tool's and another
//             collector's): reported at once when one more matches than at the last pass,
//             and again at every flush while it stays, so that a second collector that
//             matches between two flushes is never missed;
//   draw      with a terminal, the screen when the prompt changed and at least every
//             draw_period;
//   log       without a terminal: a line when the step changes ("[3/12] title (notice)"),
//             and the notice when it changes, at its level (Prompt::notice_level);
//   done      the protocol is done: the loop ends.
// Not thread-safe: the component's loop is its one caller.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "teleop/collect/collector.hpp"

namespace teleop::collect {

struct LoopTimings {
  std::int64_t prompt_period_ns = 40'000'000;     // 25 Hz
  std::int64_t command_period_ns = 20'000'000;    // the hand commands' (rate_hz: 50 by default)
  std::int64_t flush_period_ns = 1'000'000'000;   // flush_s
  std::int64_t draw_period_ns = 100'000'000;      // the terminal's screen, 10 Hz
};

/// One pass's view of the collector and the domain.
struct LoopInput {
  std::int64_t now_ns = 0;
  const Prompt* prompt = nullptr;  // the collector's prompt at now_ns (not null)
  bool changed = false;            // Collector::tick() said the phase or step changed
  std::size_t labels = 0;          // the collector's labels
  int prompt_writers = 0;          // writers matched on teleop/collect/prompt (this tool's too)
};

struct LogLine {
  NoticeLevel level = NoticeLevel::kInfo;
  std::string text;
};

struct LoopActions {
  bool publish_prompt = false;
  bool publish_command = false;
  double command_dt_s = 0.0;  // with publish_command: the time the command's step covers
  bool write_labels = false;
  bool flush = false;
  /// Other collectors prompting on the domain (prompt_writers - 1) when they are to be
  /// reported this pass; 0 otherwise.
  int other_collectors = 0;
  bool draw = false;
  std::vector<LogLine> log;  // without a terminal only
  bool done = false;
};

/// "classifier power motion 3/15", "progress semi-power level 0.4 round 2/10", "direct pair
/// 5/250 (index)": the step's one-line title.
std::string step_title(const Step& s, const ProtocolConfig& c);

class CollectLoop {
 public:
  /// `hand`: hand commands are published; `terminal`: a screen is drawn (no log lines).
  /// `now_ns`: the start (the first flush is a flush period after it; the first prompt,
  /// command and screen at the first pass).
  CollectLoop(const LoopTimings& timings, const ProtocolConfig& protocol, bool hand,
              bool terminal, std::int64_t now_ns);

  /// One pass at in.now_ns (non-decreasing).
  [[nodiscard]] LoopActions step(const LoopInput& in);

 private:
  LoopTimings timings_;
  ProtocolConfig protocol_;
  bool hand_, terminal_;
  std::int64_t next_prompt_ = 0, next_command_ = 0, next_draw_ = 0, next_flush_;
  int last_prompt_writers_ = 0;
  std::size_t labels_written_ = 0;
  std::size_t last_step_ = static_cast<std::size_t>(-1);
  std::string last_notice_;
};

}  // namespace teleop::collect
