#pragma once
// The waypoint editor of teleop-waypoints (docs/waypoints.md): paper 2's "signal mixer" step,
// recording a hand's 18 waypoints (3 gestures x p = 0, 0.2, ..., 1, each 12 motor commands)
// while the hand shows every value live. Pure: keys and elapsed time in, the motor command
// to publish and the table out; no terminal, no DDS, no clock.
//
// Two motor vectors, both in the hand's motor units (0..1, 0 open):
//  - the target: what the keys set (a step of the selected motor, a waypoint recalled, the
//    preview's playback);
//  - the output: what is published. Every tick it moves toward the target by at most
//    min(coarse_step, max_speed * dt) per motor, so no published command differs from the
//    previous one by more than the coarse step, whatever the keys did.
// Both are saturated into the hand's limits and kept on a grid of kQuantum (the ADAPT's CAN
// resolution), so that a value written to a file reads back as typed ("0.35", not
// "0.35000000000000003").

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "teleop/gesture/gesture.hpp"

namespace teleop::waypoints {

using gesture::kGestures;
using gesture::kMotors;
using gesture::kWaypoints;
using gesture::Motors;
using gesture::Waypoints;

/// Motor values are kept on a grid of kQuantum (motor units): kGridPerUnit steps per unit.
constexpr double kGridPerUnit = 10000.0;
constexpr double kQuantum = 1.0 / kGridPerUnit;

/// Where a waypoint's values come from.
enum class Origin {
  kMissing,   // nothing yet (a blank start): the file cannot be written
  kSource,    // kept from the waypoint source the editor started from
  kCaptured,  // captured in this session
};

/// A key, as KeyDecoder makes them from the terminal's bytes (one line per binding).
// clang-format off
enum class Key {
  kNone,
  kMotor0, kMotor1, kMotor2, kMotor3, kMotor4, kMotor5,  // '0'..'9', 'a', 'b'
  kMotor6, kMotor7, kMotor8, kMotor9, kMotor10, kMotor11,
  kPrevMotor, kNextMotor,    // left, right arrows
  kFineUp, kFineDown,        // up / '+', down / '-'
  kCoarseUp, kCoarseDown,    // PgUp / ']', PgDn / '['
  kNextGesture, kPrevGesture,    // 'g', 'G'
  kNextWaypoint, kPrevWaypoint,  // 'w', 'W'
  kGoToWaypoint,             // 'l': the target becomes the selected waypoint's values
  kCapture,                  // 'c', Enter: the target becomes the selected waypoint
  kPreview,                  // 'p': sweep the gesture's playback p 0 -> 1 -> 0; any key
                             // then stops it and does nothing else (but Ctrl-C)
  kUndo, kRedo,              // 'u', 'r'
  kWrite,                    // 's'
  kQuit,                     // 'q'
  kInterrupt,                // Ctrl-C as a byte (when the terminal does not signal)
  kEscape,                   // Esc: stops a preview, cancels a pending quit
  kOther,                    // any other key
};
// clang-format on

struct EditorConfig {
  Motors min{};  // the hand's limits per motor, motor units; min < max
  Motors max{};
  std::array<std::string, kMotors> names;  // the motors' names, for the screen
  double fine_step = 0.01;                 // motor units, > 0, <= coarse_step
  double coarse_step = 0.05;               // motor units, > 0: also the largest change per tick
  double max_speed = 0.5;                  // motor units/s, > 0: the output's speed limit
  double preview_s = 4.0;                  // s, > 0: one preview sweep 0 -> 1 -> 0
};

/// "" when `c` is usable, else what is wrong ("fine_step 0.2 > coarse_step 0.1").
std::string check_editor_config(const EditorConfig& c);

/// What handle() asks the caller to do.
enum class Request {
  kNone,
  kWrite,  // write the table (the caller checks missing() first, or calls write_refusal())
  kQuit,   // end the session
};

/// Not thread-safe: one caller at a time (teleop-waypoints' key and command threads share
/// it under a mutex).
class WaypointEditor {
 public:
  /// Starts from `source` (each waypoint kSource), or with every waypoint kMissing when
  /// `blank`; power p = 0 selected, motor 0. The target and output start at that waypoint's
  /// values until start_from() says where the hand is.
  /// @throws teleop::Error when check_editor_config(config) is not "".
  WaypointEditor(const EditorConfig& config, const Waypoints& source, bool blank);

  /// Sets the output (and the target) to `measured`, saturated: the first command then
  /// equals where the hand is. Call once, before the first tick that is published.
  void start_from(const Motors& measured);

  /// What `key` does (the table in docs/waypoints.md); message() says so.
  Request handle(Key key);
  /// Advances the preview and the output by `dt_s` (s; a negative or non-finite one counts as
  /// 0) and returns the output: the command to publish now.
  const Motors& tick(double dt_s);

  /// "power p=0.2, precision p=1" for the waypoints still kMissing; "" when none.
  std::string missing() const;
  /// Call after the table was written: nothing is unsaved any more.
  void mark_written();

  const EditorConfig& config() const { return config_; }
  std::size_t motor() const { return motor_; }
  std::size_t gesture_index() const { return gesture_; }
  std::size_t level() const { return level_; }
  /// p of the selected level: 0, 0.2, ..., 1.
  double level_p() const { return static_cast<double>(level_) / (kWaypoints - 1); }
  const Motors& target() const { return target_; }
  const Motors& output() const { return output_; }
  const Waypoints& table() const { return table_; }
  Origin origin(std::size_t g, std::size_t level) const { return origin_[g][level]; }
  bool previewing() const { return preview_t_.has_value(); }
  /// The preview's p now (0..1); nullopt when not previewing.
  std::optional<double> preview_p() const;
  /// The table changed (a capture, an undo, a redo) since it was last written.
  bool unsaved() const { return unsaved_; }
  /// One line about what the last key did ("captured power p=0.4"); "" when nothing.
  const std::string& message() const { return message_; }

 private:
  struct Edit {
    std::size_t gesture, level;
    Motors before, after;
    Origin before_origin, after_origin;
  };
  void step(double delta);
  void set_target(const Motors& m);
  double clamp(std::size_t motor, double v) const;
  std::string where() const;

  EditorConfig config_;
  Waypoints table_;
  std::array<std::array<Origin, kWaypoints>, kGestures> origin_{};
  Motors target_{}, output_{};
  std::size_t motor_ = 0, gesture_ = 0, level_ = 0;
  std::optional<double> preview_t_;  // s into the preview sweep
  Motors before_preview_{};
  std::vector<Edit> undo_, redo_;
  bool unsaved_ = false;
  bool quit_pending_ = false;
  std::string message_;
};

/// Turns the terminal's bytes into keys: single characters, and the escape sequences of the
/// arrows and page keys (ESC [ A..D, ESC [ 5 ~, ESC [ 6 ~; also ESC O A..D). An ESC that ends
/// a feed() is taken as the Esc key.
class KeyDecoder {
 public:
  std::vector<Key> feed(const char* bytes, std::size_t n);

 private:
  std::string pending_;
};

/// What the screen shows of the hand and the link, besides the editor.
struct HandView {
  std::optional<Motors> measured;  // the hand's measured motors (teleop/hand/state)
  std::string status;              // "OK", "STALE_COMMAND", ...; "" before any state
  std::string command_source;      // whose commands the server applies
  unsigned command_writers = 0;    // command writers the server sees
  bool obeys_us = false;           // command_source is this tool
  bool publishing = false;
  std::uint64_t published = 0;  // commands published so far
  std::string hand;             // the hand profile, for the title
  std::string out_file;         // where `s` writes
  std::string notice;           // a line from the caller ("written FILE", ...)
};

/// The whole screen, for a terminal of at least 96 x 32: ANSI "home", then lines each ending
/// in "erase to the end of the line" and "\r\n", then "erase below".
std::string render(const WaypointEditor& editor, const HandView& view);

}  // namespace teleop::waypoints
