#pragma once
// The terminal of an interactive tool in raw mode, restored by the destructor on every way
// out of its scope (return, exception; SIGINT/SIGTERM end the tool's loop, which returns).

#include <termios.h>

#include <string>

namespace teleop::waypoints {

/// Switches `in_fd` (a terminal) to non-canonical input without echo, reads returning at once
/// (VMIN 0, VTIME 0); output processing and Ctrl-C (SIGINT) stay as they were, Ctrl-Z and
/// Ctrl-\ are plain keys (no SIGTSTP, no SIGQUIT: neither would restore the terminal).
/// Enters the alternate screen and hides the cursor; the destructor shows the cursor, leaves
/// the alternate screen and puts back the settings found. The screen is written to `out_fd`.
/// Not copyable or movable.
class RawTerminal {
 public:
  /// @throws teleop::Error when `in_fd` is not a terminal or its settings cannot be changed.
  RawTerminal(int in_fd, int out_fd);
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  /// Writes all of `text` to the terminal (retrying on EINTR); false on an error.
  bool write(const std::string& text) const;

 private:
  int in_fd_, out_fd_;
  termios saved_{};
};

}  // namespace teleop::waypoints
