// teleop-waypoints' editor: saturation, the step limit on what is published, capture, undo and
// redo, the preview's playback, missing waypoints, the key decoder and the screen.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "teleop/core/error.hpp"
#include "teleop/waypoints/editor.hpp"

namespace teleop::waypoints {
namespace {

EditorConfig adapt_like() {
  EditorConfig c;
  c.min.fill(0.0);
  c.max.fill(1.0);
  for (std::size_t m = 0; m < kMotors; ++m) c.names[m] = "motor_" + std::to_string(m);
  return c;
}

Motors filled(double v) {
  Motors m{};
  m.fill(v);
  return m;
}

TEST(WaypointEditor, StartsFromTheSourceWithEveryWaypointKept) {
  const WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), false);
  EXPECT_EQ(e.missing(), "");
  EXPECT_EQ(e.origin(2, 5), Origin::kSource);
  EXPECT_EQ(e.table(), gesture::default_adapt_waypoints());
  EXPECT_EQ(e.target(), gesture::default_adapt_waypoints()[0][0]);
  EXPECT_FALSE(e.unsaved());
}

TEST(WaypointEditor, ABlankStartMissesAllEighteen) {
  const WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), true);
  EXPECT_EQ(e.missing(),
            "power p=0, power p=0.2, power p=0.4, power p=0.6, power p=0.8, power p=1, "
            "semi-power p=0, semi-power p=0.2, semi-power p=0.4, semi-power p=0.6, "
            "semi-power p=0.8, semi-power p=1, precision p=0, precision p=0.2, precision p=0.4, "
            "precision p=0.6, precision p=0.8, precision p=1");
}

TEST(WaypointEditor, RefusesABadConfig) {
  EditorConfig c = adapt_like();
  c.fine_step = 0.2;
  c.coarse_step = 0.1;
  EXPECT_EQ(check_editor_config(c), "fine_step 0.2 > coarse_step 0.1");
  EXPECT_THROW(WaypointEditor(c, gesture::default_adapt_waypoints(), false), Error);
  c = adapt_like();
  c.max[3] = 0.0;
  EXPECT_EQ(check_editor_config(c), "limits of motor 3: expected min < max");
}

TEST(WaypointEditor, StepsTheSelectedMotorOnTheGridAndSaturatesAtTheLimits) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), true);
  e.start_from(filled(0.0));
  e.handle(Key::kMotor4);
  for (int i = 0; i < 7; ++i) e.handle(Key::kFineUp);
  EXPECT_EQ(e.target()[4], 0.07);  // exactly: on the 1e-4 grid
  e.handle(Key::kCoarseUp);
  EXPECT_EQ(e.target()[4], 0.12);
  for (int i = 0; i < 30; ++i) e.handle(Key::kCoarseUp);
  EXPECT_EQ(e.target()[4], 1.0);
  EXPECT_NE(e.message().find("(at its limit)"), std::string::npos) << e.message();
  for (int i = 0; i < 30; ++i) e.handle(Key::kCoarseDown);
  EXPECT_EQ(e.target()[4], 0.0);
  for (std::size_t m = 0; m < kMotors; ++m) {
    if (m != 4) {
      EXPECT_EQ(e.target()[m], 0.0) << "motor " << m;
    }
  }
}

TEST(WaypointEditor, AMeasuredStartOutsideTheLimitsIsSaturated) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), false);
  Motors m = filled(0.5);
  m[0] = -0.2;
  m[1] = 1.7;
  m[2] = std::nan("");
  e.start_from(m);
  EXPECT_EQ(e.output()[0], 0.0);
  EXPECT_EQ(e.output()[1], 1.0);
  EXPECT_EQ(e.output()[2], gesture::default_adapt_waypoints()[0][0][2]);  // kept
  EXPECT_EQ(e.output()[3], 0.5);
}

TEST(WaypointEditor, ThePublishedCommandNeverJumpsMoreThanTheCoarseStep) {
  // Seeded random keys, including waypoints recalled far away and previews.
  std::mt19937 rng(42);
  EditorConfig c = adapt_like();
  c.max_speed = 2.0;  // fast enough that the coarse step is the binding limit at 50 ms ticks
  WaypointEditor e(c, gesture::default_adapt_waypoints(), false);
  e.start_from(filled(0.0));
  Motors last = e.output();
  const Key keys[] = {Key::kCoarseUp,    Key::kCoarseDown,   Key::kFineUp,       Key::kNextMotor,
                      Key::kNextGesture, Key::kNextWaypoint, Key::kGoToWaypoint, Key::kPreview,
                      Key::kCapture,     Key::kUndo,         Key::kRedo,         Key::kMotor11};
  std::uniform_int_distribution<std::size_t> pick(0, std::size(keys) - 1);
  std::uniform_real_distribution<double> dt(0.0, 0.2);
  for (int i = 0; i < 5000; ++i) {
    for (int k = 0; k < 3; ++k) e.handle(keys[pick(rng)]);
    const Motors& out = e.tick(dt(rng));
    for (std::size_t m = 0; m < kMotors; ++m) {
      ASSERT_LE(std::abs(out[m] - last[m]), c.coarse_step + 1e-12) << "tick " << i;
      ASSERT_GE(out[m], 0.0);
      ASSERT_LE(out[m], 1.0);
    }
    last = out;
  }
}

TEST(WaypointEditor, TheOutputFollowsTheTargetAtTheSpeedLimit) {
  EditorConfig c = adapt_like();
  c.max_speed = 0.5;
  WaypointEditor e(c, gesture::default_adapt_waypoints(), false);
  e.start_from(filled(0.0));
  e.handle(Key::kMotor2);
  for (int i = 0; i < 4; ++i) e.handle(Key::kCoarseUp);  // target 0.2
  e.tick(0.02);
  EXPECT_DOUBLE_EQ(e.output()[2], 0.01);  // 0.5/s x 20 ms
  for (int i = 0; i < 19; ++i) e.tick(0.02);
  EXPECT_NEAR(e.output()[2], 0.2, 1e-12);
  e.tick(0.02);
  EXPECT_EQ(e.output()[2], 0.2);  // exactly on the target once within reach
}

TEST(WaypointEditor, CapturesTheCommandAsTheSelectedWaypointAndUndoesAndRedoes) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), false);
  e.start_from(filled(0.3));
  e.handle(Key::kNextGesture);   // semi-power
  e.handle(Key::kNextWaypoint);  // p = 0.2
  e.handle(Key::kNextWaypoint);  // p = 0.4
  e.handle(Key::kMotor11);
  e.handle(Key::kCoarseUp);
  EXPECT_EQ(e.handle(Key::kCapture), Request::kNone);
  EXPECT_EQ(e.message(), "captured semi-power p=0.4");
  Motors expected = filled(0.3);
  expected[11] = 0.35;
  EXPECT_EQ(e.table()[1][2], expected);
  EXPECT_EQ(e.origin(1, 2), Origin::kCaptured);
  EXPECT_TRUE(e.unsaved());
  e.handle(Key::kUndo);
  EXPECT_EQ(e.table()[1][2], gesture::default_adapt_waypoints()[1][2]);
  EXPECT_EQ(e.origin(1, 2), Origin::kSource);
  EXPECT_EQ(e.handle(Key::kUndo), Request::kNone);
  EXPECT_EQ(e.message(), "nothing to undo");
  e.handle(Key::kRedo);
  EXPECT_EQ(e.table()[1][2], expected);
  EXPECT_EQ(e.message(), "redone: capture of semi-power p=0.4");
}

TEST(WaypointEditor, GoesToAKeptWaypointButNotToAMissingOne) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), false);
  e.start_from(filled(0.0));
  e.handle(Key::kPrevWaypoint);  // p = 1
  e.handle(Key::kGoToWaypoint);
  EXPECT_EQ(e.target(), gesture::default_adapt_waypoints()[0][5]);
  WaypointEditor blank(adapt_like(), gesture::default_adapt_waypoints(), true);
  blank.start_from(filled(0.2));
  blank.handle(Key::kGoToWaypoint);
  EXPECT_EQ(blank.target(), filled(0.2));
  EXPECT_EQ(blank.message(), "power p=0 is not captured yet: nothing to go to");
}

TEST(WaypointEditor, PreviewPlaysTheGestureZeroToOneToZeroAndReturns) {
  EditorConfig c = adapt_like();
  c.preview_s = 2.0;
  c.max_speed = 2.0;
  c.coarse_step = 0.2;
  const Waypoints& w = gesture::default_adapt_waypoints();
  WaypointEditor e(c, w, false);
  e.start_from(w[2][0]);        // precision p = 0
  e.handle(Key::kPrevGesture);  // precision
  ASSERT_EQ(e.gesture_index(), 2u);
  const Motors before = e.target();
  e.handle(Key::kPreview);
  ASSERT_TRUE(e.previewing());
  e.tick(0.5);
  EXPECT_DOUBLE_EQ(*e.preview_p(), 0.5);
  for (std::size_t m = 0; m < kMotors; ++m) {
    EXPECT_NEAR(e.target()[m], gesture::playback(w, gesture::Gesture::kPrecision, 0.5)[m], 1e-4);
  }
  e.tick(0.5);
  EXPECT_DOUBLE_EQ(*e.preview_p(), 1.0);
  e.tick(0.5);
  EXPECT_DOUBLE_EQ(*e.preview_p(), 0.5);
  e.tick(0.6);
  EXPECT_FALSE(e.previewing());
  EXPECT_EQ(e.target(), before);
  EXPECT_EQ(e.message(), "preview done");
}

TEST(WaypointEditor, AnyKeyStopsAPreviewAndDoesNothingElse) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), false);
  e.start_from(filled(0.1));
  for (const Key k : {Key::kOther, Key::kCapture, Key::kQuit, Key::kCoarseUp}) {
    e.handle(Key::kPreview);
    e.tick(1.0);
    EXPECT_EQ(e.handle(k), Request::kNone);
    EXPECT_FALSE(e.previewing());
    EXPECT_EQ(e.target(), filled(0.1));
    EXPECT_EQ(e.origin(0, 0), Origin::kSource);
  }
  e.handle(Key::kPreview);
  EXPECT_EQ(e.handle(Key::kInterrupt), Request::kQuit);
}

TEST(WaypointEditor, RefusesToPreviewAGestureWithMissingWaypoints) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), true);
  e.handle(Key::kPreview);
  EXPECT_FALSE(e.previewing());
  EXPECT_EQ(e.message(), "cannot preview power: not every waypoint of it is captured");
}

TEST(WaypointEditor, AsksTwiceBeforeQuittingWithUnsavedCaptures) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), false);
  EXPECT_EQ(e.handle(Key::kQuit), Request::kQuit);  // nothing unsaved
  e.handle(Key::kCapture);
  EXPECT_EQ(e.handle(Key::kQuit), Request::kNone);
  EXPECT_EQ(e.message(), "unsaved captures: q again quits without writing, s writes");
  EXPECT_EQ(e.handle(Key::kQuit), Request::kQuit);
  e.mark_written();
  EXPECT_FALSE(e.unsaved());
  EXPECT_EQ(e.handle(Key::kInterrupt), Request::kQuit);
  EXPECT_EQ(e.handle(Key::kWrite), Request::kWrite);
}

TEST(WaypointEditor, CapturingAllEighteenLeavesNoneMissing) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), true);
  for (std::size_t g = 0; g < kGestures; ++g) {
    for (std::size_t l = 0; l < kWaypoints; ++l) {
      e.handle(Key::kCapture);
      e.handle(Key::kNextWaypoint);
    }
    e.handle(Key::kNextGesture);
  }
  EXPECT_EQ(e.missing(), "");
}

TEST(KeyDecoder, DecodesCharactersArrowsAndPageKeys) {
  KeyDecoder d;
  const std::string bytes = "3ab+-][\x1b[A\x1b[B\x1b[C\x1b[D\x1b[5~\x1b[6~\x1bOAcq\r\x03x";
  EXPECT_EQ(d.feed(bytes.data(), bytes.size()),
            (std::vector<Key>{Key::kMotor3, Key::kMotor10, Key::kMotor11, Key::kFineUp,
                              Key::kFineDown, Key::kCoarseUp, Key::kCoarseDown, Key::kFineUp,
                              Key::kFineDown, Key::kNextMotor, Key::kPrevMotor, Key::kCoarseUp,
                              Key::kCoarseDown, Key::kFineUp, Key::kCapture, Key::kQuit,
                              Key::kCapture, Key::kInterrupt, Key::kOther}));
}

TEST(KeyDecoder, WaitsForTheRestOfASplitSequenceAndTakesALoneEscAsEsc) {
  KeyDecoder d;
  EXPECT_EQ(d.feed("\x1b[", 2), std::vector<Key>{});
  EXPECT_EQ(d.feed("5~", 2), std::vector<Key>{Key::kCoarseUp});
  EXPECT_EQ(d.feed("\x1b", 1), std::vector<Key>{Key::kEscape});
  EXPECT_EQ(d.feed("\x1b[2~", 4), std::vector<Key>{Key::kOther});
}

TEST(Render, ShowsTheMotorsTheTableAndWhatIsMissing) {
  WaypointEditor e(adapt_like(), gesture::default_adapt_waypoints(), true);
  e.start_from(filled(0.25));
  e.handle(Key::kCapture);
  HandView v;
  v.measured = filled(0.125);
  v.status = "OK";
  v.command_source = "waypoints@lab";
  v.command_writers = 1;
  v.obeys_us = true;
  v.publishing = true;
  v.hand = "'adapt'";
  v.out_file = "out.yaml";
  const std::string s = render(e, v);
  EXPECT_NE(s.find(">0  motor_0              0.2500  0.2500  0.1250    0.2500"), std::string::npos)
      << s;
  EXPECT_NE(s.find("power         [C]   .    .    .    .    . "), std::string::npos) << s;
  EXPECT_NE(s.find("missing: power p=0.2, "), std::string::npos) << s;
  EXPECT_NE(s.find("hand state: OK, commands applied from 'waypoints@lab' (1 command writer)"),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("NOT THIS TOOL"), std::string::npos);
  v.obeys_us = false;
  v.command_source = "mapper@lab";
  v.command_writers = 2;
  EXPECT_NE(render(e, v).find("(2 command writers)  NOT THIS TOOL: stop the other writer"),
            std::string::npos);
}

}  // namespace
}  // namespace teleop::waypoints
