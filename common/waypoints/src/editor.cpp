#include "teleop/waypoints/editor.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"

namespace teleop::waypoints {
namespace {

// Divided by the grid's count, not multiplied by kQuantum: k / 10000 is the double nearest
// the decimal, which format_double() then writes as that decimal.
double quantise(double v) { return std::round(v * kGridPerUnit) / kGridPerUnit; }

std::string level_name(std::size_t g, std::size_t level) {
  return std::string(gesture::gesture_name(gesture::gesture_at(g))) +
         " p=" + format_double(static_cast<double>(level) / (kWaypoints - 1), 2);
}

struct CharacterKey {
  char c;
  Key key;
};
// Enter arrives as '\r' (ICRNL off) or '\n'; Ctrl-C as a byte only when it does not signal.
constexpr CharacterKey kCharacterKeys[] = {
    {'a', Key::kMotor10},      {'b', Key::kMotor11},      {'+', Key::kFineUp},
    {'=', Key::kFineUp},       {'-', Key::kFineDown},     {'_', Key::kFineDown},
    {']', Key::kCoarseUp},     {'[', Key::kCoarseDown},   {'g', Key::kNextGesture},
    {'G', Key::kPrevGesture},  {'w', Key::kNextWaypoint}, {'W', Key::kPrevWaypoint},
    {'l', Key::kGoToWaypoint}, {'c', Key::kCapture},      {'\r', Key::kCapture},
    {'\n', Key::kCapture},     {'p', Key::kPreview},      {'u', Key::kUndo},
    {'r', Key::kRedo},         {'s', Key::kWrite},        {'q', Key::kQuit},
    {'\x03', Key::kInterrupt},
};

}  // namespace

std::string check_editor_config(const EditorConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(c.fine_step)) return "fine_step " + format_double(c.fine_step) + ", expected > 0";
  if (!positive(c.coarse_step) || c.coarse_step > 1.0) {
    return "coarse_step " + format_double(c.coarse_step) + ", expected in (0, 1]";
  }
  if (c.fine_step > c.coarse_step) {
    return "fine_step " + format_double(c.fine_step) + " > coarse_step " +
           format_double(c.coarse_step);
  }
  if (!positive(c.max_speed)) return "max_speed " + format_double(c.max_speed) + ", expected > 0";
  if (!positive(c.preview_s)) return "preview_s " + format_double(c.preview_s) + ", expected > 0";
  for (std::size_t m = 0; m < kMotors; ++m) {
    if (!(std::isfinite(c.min[m]) && std::isfinite(c.max[m]) && c.min[m] < c.max[m])) {
      return "limits of motor " + std::to_string(m) + ": expected min < max";
    }
  }
  return "";
}

WaypointEditor::WaypointEditor(const EditorConfig& config, const Waypoints& source, bool blank)
    : config_(config), table_(source) {
  if (const std::string why = check_editor_config(config_); !why.empty()) {
    throw Error("waypoint editor: " + why);
  }
  for (auto& g : origin_) g.fill(blank ? Origin::kMissing : Origin::kSource);
  if (blank) {
    for (auto& g : table_) {
      for (auto& row : g) row = config_.min;
    }
  }
  set_target(table_[0][0]);
  output_ = target_;
}

double WaypointEditor::clamp(std::size_t motor, double v) const {
  // The grid may put a limit's neighbour outside it: clamp after rounding.
  return std::clamp(quantise(v), config_.min[motor], config_.max[motor]);
}

void WaypointEditor::set_target(const Motors& m) {
  for (std::size_t i = 0; i < kMotors; ++i) {
    target_[i] = std::isfinite(m[i]) ? clamp(i, m[i]) : target_[i];
  }
}

void WaypointEditor::start_from(const Motors& measured) {
  set_target(measured);
  output_ = target_;
}

std::string WaypointEditor::where() const { return level_name(gesture_, level_); }

void WaypointEditor::step(double delta) {
  const double before = target_[motor_];
  target_[motor_] = clamp(motor_, target_[motor_] + delta);
  message_ = "motor " + std::to_string(motor_) + " " + config_.names[motor_] + ": " +
             format_double(target_[motor_]);
  if (target_[motor_] == before) message_ += " (at its limit)";
}

Request WaypointEditor::handle(Key key) {
  if (key == Key::kNone) return Request::kNone;
  if (preview_t_) {
    // Any key ends a preview and does nothing else (Ctrl-C still quits); the hand returns
    // (speed-limited) to where it was.
    preview_t_.reset();
    target_ = before_preview_;
    message_ = "preview stopped";
    if (key != Key::kInterrupt) return Request::kNone;
  }
  if (key != Key::kQuit) quit_pending_ = false;
  const auto k = static_cast<int>(key);
  if (k >= static_cast<int>(Key::kMotor0) && k <= static_cast<int>(Key::kMotor11)) {
    motor_ = static_cast<std::size_t>(k - static_cast<int>(Key::kMotor0));
    message_ = "motor " + std::to_string(motor_) + " " + config_.names[motor_];
    return Request::kNone;
  }
  switch (key) {
    case Key::kPrevMotor:
      motor_ = (motor_ + kMotors - 1) % kMotors;
      message_.clear();
      break;
    case Key::kNextMotor:
      motor_ = (motor_ + 1) % kMotors;
      message_.clear();
      break;
    case Key::kFineUp:
      step(config_.fine_step);
      break;
    case Key::kFineDown:
      step(-config_.fine_step);
      break;
    case Key::kCoarseUp:
      step(config_.coarse_step);
      break;
    case Key::kCoarseDown:
      step(-config_.coarse_step);
      break;
    case Key::kNextGesture:
      gesture_ = (gesture_ + 1) % kGestures;
      message_ = "waypoint " + where();
      break;
    case Key::kPrevGesture:
      gesture_ = (gesture_ + kGestures - 1) % kGestures;
      message_ = "waypoint " + where();
      break;
    case Key::kNextWaypoint:
      level_ = (level_ + 1) % kWaypoints;
      message_ = "waypoint " + where();
      break;
    case Key::kPrevWaypoint:
      level_ = (level_ + kWaypoints - 1) % kWaypoints;
      message_ = "waypoint " + where();
      break;
    case Key::kGoToWaypoint:
      if (origin_[gesture_][level_] == Origin::kMissing) {
        message_ = where() + " is not captured yet: nothing to go to";
      } else {
        set_target(table_[gesture_][level_]);
        message_ = "going to " + where();
      }
      break;
    case Key::kCapture: {
      const Edit e{.gesture = gesture_,
                   .level = level_,
                   .before = table_[gesture_][level_],
                   .after = target_,
                   .before_origin = origin_[gesture_][level_],
                   .after_origin = Origin::kCaptured};
      table_[gesture_][level_] = target_;
      origin_[gesture_][level_] = Origin::kCaptured;
      undo_.push_back(e);
      redo_.clear();
      unsaved_ = true;
      message_ = "captured " + where();
      break;
    }
    case Key::kUndo:
    case Key::kRedo: {
      auto& from = key == Key::kUndo ? undo_ : redo_;
      auto& to = key == Key::kUndo ? redo_ : undo_;
      if (from.empty()) {
        message_ = key == Key::kUndo ? "nothing to undo" : "nothing to redo";
        break;
      }
      const Edit e = from.back();
      from.pop_back();
      const bool undo = key == Key::kUndo;
      table_[e.gesture][e.level] = undo ? e.before : e.after;
      origin_[e.gesture][e.level] = undo ? e.before_origin : e.after_origin;
      to.push_back(e);
      unsaved_ = true;
      gesture_ = e.gesture;
      level_ = e.level;
      message_ = (undo ? "undone: capture of " : "redone: capture of ") + where();
      break;
    }
    case Key::kPreview:
      if (std::count(origin_[gesture_].begin(), origin_[gesture_].end(), Origin::kMissing) > 0) {
        message_ = "cannot preview " +
                   std::string(gesture::gesture_name(gesture::gesture_at(gesture_))) +
                   ": not every waypoint of it is captured";
        break;
      }
      before_preview_ = target_;
      preview_t_ = 0.0;
      message_ = "preview of " + std::string(gesture::gesture_name(gesture::gesture_at(gesture_))) +
                 ": p 0 -> 1 -> 0 (any key stops it)";
      break;
    case Key::kWrite:
      return Request::kWrite;
    case Key::kQuit:
      if (unsaved_ && !quit_pending_) {
        quit_pending_ = true;
        message_ = "unsaved captures: q again quits without writing, s writes";
        break;
      }
      return Request::kQuit;
    case Key::kInterrupt:
      return Request::kQuit;
    case Key::kEscape:
      message_.clear();
      break;
    default:
      break;
  }
  return Request::kNone;
}

std::optional<double> WaypointEditor::preview_p() const {
  if (!preview_t_) return std::nullopt;
  const double half = config_.preview_s / 2.0;
  const double t = std::min(*preview_t_, config_.preview_s);
  return t <= half ? t / half : (config_.preview_s - t) / half;
}

const Motors& WaypointEditor::tick(double dt_s) {
  const double dt = std::isfinite(dt_s) && dt_s > 0.0 ? dt_s : 0.0;
  if (preview_t_) {
    *preview_t_ += dt;
    if (*preview_t_ >= config_.preview_s) {
      preview_t_.reset();
      target_ = before_preview_;
      message_ = "preview done";
    } else {
      set_target(gesture::playback(table_, gesture::gesture_at(gesture_), *preview_p()));
    }
  }
  const double limit = std::min(config_.coarse_step, config_.max_speed * dt);
  for (std::size_t m = 0; m < kMotors; ++m) {
    const double d = std::clamp(target_[m] - output_[m], -limit, limit);
    // Exactly onto the target when within reach, so that the output settles on the grid.
    output_[m] = std::abs(target_[m] - output_[m]) <= limit ? target_[m] : output_[m] + d;
    output_[m] = std::clamp(output_[m], config_.min[m], config_.max[m]);
  }
  return output_;
}

std::string WaypointEditor::missing() const {
  std::string out;
  for (std::size_t g = 0; g < kGestures; ++g) {
    for (std::size_t l = 0; l < kWaypoints; ++l) {
      if (origin_[g][l] != Origin::kMissing) continue;
      out += (out.empty() ? "" : ", ") + level_name(g, l);
    }
  }
  return out;
}

void WaypointEditor::mark_written() {
  unsaved_ = false;
  quit_pending_ = false;
}

std::vector<Key> KeyDecoder::feed(const char* bytes, std::size_t n) {
  pending_.append(bytes, n);
  std::vector<Key> keys;
  std::size_t i = 0;
  while (i < pending_.size()) {
    const char c = pending_[i];
    if (c == '\x1b') {
      if (i + 1 >= pending_.size()) {
        keys.push_back(Key::kEscape);  // a lone ESC at the end of what arrived
        ++i;
        continue;
      }
      const char intro = pending_[i + 1];
      if (intro != '[' && intro != 'O') {
        keys.push_back(Key::kEscape);
        ++i;
        continue;
      }
      // ESC [ then parameters (digits, ';') then a final byte in @..~.
      std::size_t j = i + 2;
      while (j < pending_.size() &&
             ((pending_[j] >= '0' && pending_[j] <= '9') || pending_[j] == ';'))
        ++j;
      if (j >= pending_.size()) break;  // the rest of the sequence comes with the next feed
      const std::string params = pending_.substr(i + 2, j - i - 2);
      const char final = pending_[j];
      Key k = Key::kOther;
      if (params.empty() || params == "1") {
        if (final == 'A') k = Key::kFineUp;
        if (final == 'B') k = Key::kFineDown;
        if (final == 'C') k = Key::kNextMotor;
        if (final == 'D') k = Key::kPrevMotor;
      } else if (final == '~' && params == "5") {
        k = Key::kCoarseUp;
      } else if (final == '~' && params == "6") {
        k = Key::kCoarseDown;
      }
      keys.push_back(k);
      i = j + 1;
      continue;
    }
    Key k = Key::kOther;
    if (c >= '0' && c <= '9') {
      k = static_cast<Key>(static_cast<int>(Key::kMotor0) + (c - '0'));
    } else {
      for (const auto& [ch, key] : kCharacterKeys) {
        if (ch == c) k = key;
      }
    }
    keys.push_back(k);
    ++i;
  }
  pending_.erase(0, i);
  return keys;
}

}  // namespace teleop::waypoints
