#include "teleop/collect/prompt_text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "teleop/collect/collect_loop.hpp"
#include "teleop/core/format.hpp"

namespace teleop::collect {

std::string tenths_text(double s) { return format_double(std::round(s * 10.0) / 10.0); }

std::string instruction(const Prompt& p) {
  if (p.what == nullptr) return "done";
  const Step& s = *p.what;
  const std::string g(gesture_name(s.gesture));
  switch (p.phase) {
    case Phase::kPrepare: return "open your hand and relax: next, close it in the " + g + " grasp";
    case Phase::kMove: return "CLOSE your hand in the " + g + " grasp now, smoothly, to fully closed";
    case Phase::kSettle:
      return "show the " + g + " grasp at " + std::to_string(std::lround(s.level * 100)) +
             " % closed, and keep still";
    case Phase::kHold:
      return s.kind == dataset::Kind::kDirect
                 ? "HOLD still (the hand's setting is recorded)"
                 : "HOLD the " + g + " grasp at " + std::to_string(std::lround(s.level * 100)) +
                       " % still";
    case Phase::kMatch:
      return "match the hand with your fingers (the " +
             std::string(kGroupNames[static_cast<std::size_t>(std::max(0, s.group))]) +
             " moved), then press Enter";
    case Phase::kPaused: return "paused: space resumes (the step starts over), r redoes the last";
    case Phase::kDone: return "done";
  }
  return "";
}

std::string progress_bar(double fraction, int width) {
  const int n = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
  return "[" + std::string(static_cast<std::size_t>(n), '#') +
         std::string(static_cast<std::size_t>(width - n), '.') + "]";
}

std::string screen_text(const ScreenView& v) {
  const Prompt& p = *v.prompt;
  std::ostringstream o;
  o << "\x1b[H\x1b[2J";
  o << "teleop-collect: operator " << v.operator_name << ", data set " << v.dir << "\r\n\r\n";
  const double overall =
      p.steps > 0 ? static_cast<double>(p.step) / static_cast<double>(p.steps) : 1.0;
  o << "step " << std::min(p.step + 1, p.steps) << "/" << p.steps << "  "
    << progress_bar(overall, 40) << "\r\n";
  if (p.what != nullptr) o << step_title(*p.what, *v.protocol) << "\r\n\r\n";
  o << "  " << instruction(p) << "\r\n";
  if (p.phase_s > 0.0) {
    o << "  " << progress_bar(p.phase_elapsed_s / p.phase_s, 30) << " "
      << tenths_text(std::max(0.0, p.phase_s - p.phase_elapsed_s)) << " s\r\n";
  }
  if (p.what != nullptr && p.what->kind == dataset::Kind::kDirect) {
    o << "  setting:";
    for (const double m : p.what->motors) o << " " << format_double(m);
    o << "\r\n";
  }
  if (v.hand_status) {
    o << "  hand: " << (v.hand_status->empty() ? "no state yet (not commanded)" : *v.hand_status)
      << "\r\n";
  }
  o << "\r\n  labels " << v.labels << ", glove samples " << v.received << " (" << v.refused
    << " not recorded)\r\n";
  if (!p.notice.empty()) o << "  " << p.notice << "\r\n";
  o << "\r\n  space pause/resume, r redo the last, Enter confirm a match, q stop (keeps what is "
       "complete)\r\n";
  return o.str();
}

}  // namespace teleop::collect
