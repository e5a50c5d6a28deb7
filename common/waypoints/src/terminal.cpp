#include "teleop/waypoints/terminal.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "teleop/core/error.hpp"

namespace teleop::waypoints {
namespace {
constexpr const char* kEnter = "\x1b[?1049h\x1b[?25l";  // alternate screen, cursor hidden
constexpr const char* kLeave = "\x1b[?25h\x1b[?1049l";
}  // namespace

RawTerminal::RawTerminal(int in_fd, int out_fd) : in_fd_(in_fd), out_fd_(out_fd) {
  const int fd = in_fd;
  if (isatty(fd) == 0) {
    throw Error("the input (fd " + std::to_string(fd) +
                ") is not a terminal: this tool is interactive, run it in a terminal");
  }
  if (tcgetattr(fd, &saved_) != 0) {
    throw Error(std::string("cannot read the terminal's settings: ") + std::strerror(errno));
  }
  termios raw = saved_;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_iflag &= ~static_cast<tcflag_t>(IXON | ICRNL);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  // Ctrl-Z would stop the tool with the terminal raw (and the shell would not give it back
  // raw on fg), Ctrl-\ would dump core without restoring it: both become plain keys.
  raw.c_cc[VSUSP] = _POSIX_VDISABLE;
  raw.c_cc[VQUIT] = _POSIX_VDISABLE;
  if (tcsetattr(fd, TCSAFLUSH, &raw) != 0) {
    throw Error(std::string("cannot set the terminal to raw mode: ") + std::strerror(errno));
  }
  (void)write(kEnter);
}

RawTerminal::~RawTerminal() {
  (void)write(kLeave);
  (void)tcsetattr(in_fd_, TCSAFLUSH, &saved_);
}

bool RawTerminal::write(const std::string& text) const {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(out_fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace teleop::waypoints
