#include <cstdio>

#include "teleop/core/format.hpp"
#include "teleop/waypoints/editor.hpp"

namespace teleop::waypoints {
namespace {

std::string fixed(double v, int decimals = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

char origin_mark(Origin o) {
  switch (o) {
    case Origin::kMissing:
      return '.';
    case Origin::kSource:
      return 'K';
    case Origin::kCaptured:
      return 'C';
  }
  return '?';
}

constexpr const char* kMotorKeys = "0123456789ab";

}  // namespace

std::string render(const WaypointEditor& e, const HandView& v) {
  // Home, then every line overwritten and cleared to its end, and the rest of the screen
  // cleared: no blank frame between two screens, so no flicker.
  std::string s = "\x1b[H";
  const auto line = [&s](const std::string& text) { s += text + "\x1b[K\r\n"; };
  const EditorConfig& c = e.config();
  const std::string gesture_name(gesture::gesture_name(gesture::gesture_at(e.gesture_index())));
  line("teleop-waypoints: the hand's 18 waypoints (hand " + v.hand + "), writes " + v.out_file);
  std::string link = "hand state: ";
  if (v.status.empty()) {
    link += "none yet (is teleop-hand-server --hand adapt running on this domain?)";
  } else {
    link += v.status + ", commands applied from '" + v.command_source + "' (" +
            std::to_string(v.command_writers) + " command writer" +
            (v.command_writers == 1 ? "" : "s") + ")";
    if (!v.obeys_us && !v.command_source.empty()) link += "  NOT THIS TOOL: stop the other writer";
  }
  line(link);
  line(std::string(v.publishing ? "publishing" : "NOT publishing (waiting for the hand's state)") +
       " teleop/hand/command, " + std::to_string(v.published) + " sent; fine step " +
       format_double(c.fine_step) + ", coarse " + format_double(c.coarse_step) +
       ", speed <= " + format_double(c.max_speed) + "/s");
  std::string sel =
      "selected: " + gesture_name + " p=" + format_double(e.level_p(), 2) + " (" +
      (e.origin(e.gesture_index(), e.level()) == Origin::kMissing  ? "missing"
       : e.origin(e.gesture_index(), e.level()) == Origin::kSource ? "kept from the source"
                                                                   : "captured") +
      ")";
  if (const auto p = e.preview_p()) sel += "   PREVIEW p=" + fixed(*p, 2);
  line(sel);
  line("");
  line("key motor                command  output  measured  waypoint");
  for (std::size_t m = 0; m < kMotors; ++m) {
    std::string row = std::string(m == e.motor() ? ">" : " ") + kMotorKeys[m] + "  " +
                      pad(c.names[m], 20) + " " + fixed(e.target()[m]) + "  " +
                      fixed(e.output()[m]) + "  ";
    row += v.measured ? fixed((*v.measured)[m]) : std::string("   -  ");
    row += "    ";
    row += e.origin(e.gesture_index(), e.level()) == Origin::kMissing
               ? std::string("   -")
               : fixed(e.table()[e.gesture_index()][e.level()][m]);
    line(row);
  }
  line("");
  line("waypoints (K kept from the source, C captured, . missing, [ ] selected)");
  line("              p=0  0.2  0.4  0.6  0.8    1");
  for (std::size_t g = 0; g < kGestures; ++g) {
    std::string row = pad(std::string(gesture::gesture_name(gesture::gesture_at(g))), 12);
    for (std::size_t l = 0; l < kWaypoints; ++l) {
      const bool selected = g == e.gesture_index() && l == e.level();
      row += selected ? "  [" : "   ";
      row += origin_mark(e.origin(g, l));
      row += selected ? "]" : " ";
    }
    line(row);
  }
  const std::string missing = e.missing();
  line(missing.empty() ? "all 18 waypoints present" : "missing: " + missing);
  line("");
  line("> " + e.message());
  line(v.notice.empty() ? "" : "> " + v.notice);
  line("");
  line("keys: 0-9 a b, left/right: motor   up/down + -: fine step   PgUp/PgDn ] [: coarse step");
  line("      g G: gesture   w W: waypoint   l: go to the waypoint   c Enter: capture it");
  line("      p: preview the gesture   u: undo   r: redo   s: write the file   q: quit");
  s += "\x1b[J";
  return s;
}

}  // namespace teleop::waypoints
