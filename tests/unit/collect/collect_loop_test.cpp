// teleop-collect's loop as a pure core (teleop::collect::CollectLoop): its timers, the report
// of a second collector, and what it logs at which level, with the time injected and the real
// Collector's prompts.
#include "teleop/collect/collect_loop.hpp"
#include "teleop/collect/prompt_text.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace teleop::collect {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStart = 5'000 * kMs;  // any CLOCK_MONOTONIC

ProtocolConfig small() {
  ProtocolConfig c;
  c.classifier_repetitions = 1;
  c.progress_repetitions = 1;
  c.direct_pairs = 1;
  c.prepare_s = 0.1;
  c.move_s = 0.2;
  c.settle_s = 0.1;
  c.hold_s = 0.1;
  c.match_s = 0.3;
  return c;
}

Prompt prompt(std::size_t step = 0) {
  Prompt p;
  p.step = step;
  p.steps = 10;
  p.phase = Phase::kPrepare;
  return p;
}

/// One pass at kStart + ms with nothing else changing.
LoopActions at(CollectLoop& loop, std::int64_t ms, const Prompt& p, bool changed = false,
               std::size_t labels = 0, int writers = 1) {
  return loop.step({.now_ns = kStart + ms * kMs, .prompt = &p, .changed = changed,
                    .labels = labels, .prompt_writers = writers});
}

TEST(CollectLoop, PublishesThePromptAtEachChangeAndAtLeastEvery40Ms) {
  CollectLoop loop({}, small(), false, true, kStart);
  const Prompt p = prompt();
  EXPECT_TRUE(at(loop, 0, p).publish_prompt);
  EXPECT_FALSE(at(loop, 10, p).publish_prompt);
  EXPECT_TRUE(at(loop, 20, p, true).publish_prompt);  // changed: at once, and 40 ms from here
  EXPECT_FALSE(at(loop, 50, p).publish_prompt);
  EXPECT_TRUE(at(loop, 60, p).publish_prompt);
}

TEST(CollectLoop, CommandsTheHandEveryPeriodOnlyWhenItDrivesOne) {
  CollectLoop with({.command_period_ns = 20 * kMs}, small(), true, true, kStart);
  CollectLoop without({.command_period_ns = 20 * kMs}, small(), false, true, kStart);
  const Prompt p = prompt();
  std::vector<int> sent;
  for (int ms = 0; ms <= 100; ms += 10) {
    const LoopActions a = at(with, ms, p);
    if (a.publish_command) {
      sent.push_back(ms);
      EXPECT_DOUBLE_EQ(a.command_dt_s, 0.020);
    }
    EXPECT_FALSE(at(without, ms, p).publish_command);
  }
  EXPECT_EQ(sent, (std::vector<int>{0, 20, 40, 60, 80, 100}));
}

TEST(CollectLoop, WritesTheLabelsWheneverTheirCountChangesEitherWay) {
  CollectLoop loop({}, small(), false, true, kStart);
  const Prompt p = prompt();
  EXPECT_FALSE(at(loop, 0, p, false, 0).write_labels);
  EXPECT_TRUE(at(loop, 10, p, false, 1).write_labels);
  EXPECT_FALSE(at(loop, 20, p, false, 1).write_labels);
  EXPECT_TRUE(at(loop, 30, p, false, 0).write_labels);  // a redo dropped it
}

TEST(CollectLoop, FlushesTheSessionEveryFlushPeriodFromTheStart) {
  CollectLoop loop({.flush_period_ns = 100 * kMs}, small(), false, true, kStart);
  const Prompt p = prompt();
  std::vector<int> flushed;
  for (int ms = 0; ms <= 350; ms += 10) {
    if (at(loop, ms, p).flush) flushed.push_back(ms);
  }
  EXPECT_EQ(flushed, (std::vector<int>{100, 200, 300}));
}

TEST(CollectLoop, ReportsASecondCollectorAtOnceAndAtEveryFlushWhileItStays) {
  CollectLoop loop({.flush_period_ns = 100 * kMs}, small(), false, true, kStart);
  const Prompt p = prompt();
  EXPECT_EQ(at(loop, 0, p, false, 0, 1).other_collectors, 0);
  EXPECT_EQ(at(loop, 30, p, false, 0, 2).other_collectors, 1);  // it came: at once
  EXPECT_EQ(at(loop, 40, p, false, 0, 2).other_collectors, 0);  // until the flush
  EXPECT_EQ(at(loop, 100, p, false, 0, 2).other_collectors, 1);
  EXPECT_EQ(at(loop, 110, p, false, 0, 3).other_collectors, 2);  // one more: at once
  EXPECT_EQ(at(loop, 200, p, false, 0, 1).other_collectors, 0);  // gone
}

TEST(CollectLoop, DrawsOnlyWithATerminalAtEachChangeAndEvery100MsAndThenLogsNothing) {
  CollectLoop loop({}, small(), false, true, kStart);
  Prompt p = prompt();
  p.notice = "a notice";
  std::vector<int> drawn;
  for (int ms = 0; ms <= 250; ms += 10) {
    const LoopActions a = at(loop, ms, p, ms == 150);
    if (a.draw) drawn.push_back(ms);
    EXPECT_TRUE(a.log.empty());
  }
  EXPECT_EQ(drawn, (std::vector<int>{0, 100, 150, 250}));
}

TEST(CollectLoop, LogsEachNewStepWithItsTitleAndEachNewNoticeAtItsLevel) {
  const ProtocolConfig config = small();
  Collector collector(config, 2.0, kStart);
  CollectLoop loop({}, config, false, false, kStart);
  // Waiting for the glove: the course of the protocol, at info.
  Prompt p = collector.prompt(kStart);
  LoopActions a = at(loop, 0, p);
  EXPECT_FALSE(a.draw);
  ASSERT_EQ(a.log.size(), 2u);
  EXPECT_EQ(a.log[0].text,
            "[1/22] classifier power motion 1/1 (waiting for the first glove sample (teleop/glove))");
  EXPECT_EQ(a.log[0].level, NoticeLevel::kInfo);
  EXPECT_EQ(a.log[1].text, "waiting for the first glove sample (teleop/glove)");
  EXPECT_EQ(a.log[1].level, NoticeLevel::kInfo);
  EXPECT_TRUE(at(loop, 10, p).log.empty());  // said once
  // The operator's pause: a warning; its resume too (as before); a redo at info.
  collector.on_sample(0, kStart + 20 * kMs);
  (void)collector.tick(kStart + 20 * kMs);
  collector.toggle_pause(kStart + 30 * kMs);
  p = collector.prompt(kStart + 30 * kMs);
  a = at(loop, 30, p);
  ASSERT_EQ(a.log.size(), 1u);
  EXPECT_EQ(a.log[0].level, NoticeLevel::kWarning);
  EXPECT_EQ(a.log[0].text, "paused (space resumes; the step starts over)");
  collector.toggle_pause(kStart + 40 * kMs);
  a = at(loop, 40, collector.prompt(kStart + 40 * kMs));
  ASSERT_EQ(a.log.size(), 1u);
  EXPECT_EQ(a.log[0].level, NoticeLevel::kWarning);
  collector.redo(kStart + 50 * kMs);
  a = at(loop, 50, collector.prompt(kStart + 50 * kMs));
  ASSERT_EQ(a.log.size(), 1u);
  EXPECT_EQ(a.log[0].text, "redo: step 1 starts over");
  EXPECT_EQ(a.log[0].level, NoticeLevel::kInfo);
  // A pause for a reason of the component's (a sample not recorded): a warning.
  collector.pause(kStart + 60 * kMs, "not recorded: a glove sample with a non-finite angle");
  a = at(loop, 60, collector.prompt(kStart + 60 * kMs));
  ASSERT_EQ(a.log.size(), 1u);
  EXPECT_EQ(a.log[0].level, NoticeLevel::kWarning);
}

TEST(CollectLoop, LogsAStallAsAWarningAndTheGlovesReturnAsInfo) {
  const ProtocolConfig config = small();
  Collector collector(config, 0.5, kStart);
  CollectLoop loop({}, config, false, false, kStart);
  collector.on_sample(0, kStart);
  (void)collector.tick(kStart);
  (void)at(loop, 0, collector.prompt(kStart));
  const std::int64_t stalled = kStart + 600 * kMs;
  ASSERT_TRUE(collector.tick(stalled));
  LoopActions a = at(loop, 600, collector.prompt(stalled));
  ASSERT_EQ(a.log.size(), 1u);
  EXPECT_EQ(a.log[0].level, NoticeLevel::kWarning);
  EXPECT_EQ(a.log[0].text.rfind("no glove sample for 0.6 s", 0), 0u) << a.log[0].text;
  collector.on_sample(1, stalled + 10 * kMs);
  ASSERT_TRUE(collector.tick(stalled + 10 * kMs));
  a = at(loop, 610, collector.prompt(stalled + 10 * kMs));
  ASSERT_EQ(a.log.size(), 1u);
  EXPECT_EQ(a.log[0].text, "glove samples again: step 1 starts over");
  EXPECT_EQ(a.log[0].level, NoticeLevel::kInfo);
}

TEST(CollectLoop, SaysDoneWhenTheProtocolIs) {
  CollectLoop loop({}, small(), false, false, kStart);
  Prompt p = prompt();
  EXPECT_FALSE(at(loop, 0, p).done);
  p.phase = Phase::kDone;
  p.what = nullptr;
  EXPECT_TRUE(at(loop, 10, p).done);
}

TEST(StepTitle, NamesTheStepAndItsPlaceInTheProtocol) {
  ProtocolConfig c = small();
  c.classifier_repetitions = 15;
  c.progress_repetitions = 10;
  c.direct_pairs = 250;
  const std::vector<Step> steps = make_protocol(c);
  EXPECT_EQ(step_title(steps[2], c), "classifier power motion 3/15");
  EXPECT_EQ(step_title(steps[45 + 2], c), "progress power level 0.4 round 1/10");
  EXPECT_EQ(step_title(steps[225], c).rfind("direct pair 1/250 (", 0), 0u) << step_title(steps[225], c);
}

TEST(PromptText, FillsTheBarByTheFractionClamped) {
  EXPECT_EQ(progress_bar(0.5, 10), "[#####.....]");
  EXPECT_EQ(progress_bar(-1.0, 4), "[....]");
  EXPECT_EQ(progress_bar(2.0, 4), "[####]");
  EXPECT_EQ(tenths_text(1.26), "1.3");
  EXPECT_EQ(tenths_text(2.0), "2");
}

TEST(PromptText, DrawsTheScreenWithTheHandOnlyWhenOneIsDriven) {
  const ProtocolConfig c = small();
  const std::vector<Step> steps = make_protocol(c);
  Prompt p;
  p.step = steps.size() - 1;  // the direct pair
  p.steps = steps.size();
  p.what = &steps.back();
  p.phase = Phase::kMatch;
  p.phase_s = 0.3;
  p.phase_elapsed_s = 0.1;
  p.notice = "redo: step 22 starts over";
  ScreenView v;
  v.operator_name = "alice";
  v.dir = "data/alice";
  v.prompt = &p;
  v.protocol = &c;
  v.labels = 21;
  v.received = 500;
  v.refused = 2;
  std::string s = screen_text(v);
  EXPECT_EQ(s.rfind("\x1b[H\x1b[2Jteleop-collect: operator alice, data set data/alice\r\n", 0), 0u);
  EXPECT_NE(s.find("step 22/22  [" + std::string(38, '#') + "..]\r\n"), std::string::npos) << s;
  EXPECT_NE(s.find("  " + instruction(p) + "\r\n"), std::string::npos) << s;
  EXPECT_NE(s.find(" moved), then press Enter"), std::string::npos) << s;
  EXPECT_NE(s.find("  setting:"), std::string::npos) << s;
  EXPECT_NE(s.find(" 0.2 s\r\n"), std::string::npos) << s;
  EXPECT_NE(s.find("labels 21, glove samples 500 (2 not recorded)"), std::string::npos) << s;
  EXPECT_NE(s.find("  redo: step 22 starts over\r\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("hand:"), std::string::npos) << s;
  v.hand_status = "";
  EXPECT_NE(screen_text(v).find("  hand: no state yet (not commanded)\r\n"), std::string::npos);
  v.hand_status = "OK";
  EXPECT_NE(screen_text(v).find("  hand: OK\r\n"), std::string::npos);
}

}  // namespace
}  // namespace teleop::collect
