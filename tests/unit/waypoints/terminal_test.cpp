// RawTerminal on a pseudo-terminal: raw while it lives, the settings found restored after,
// also when an exception leaves its scope; a non-terminal is refused.

#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include "teleop/core/error.hpp"
#include "teleop/waypoints/terminal.hpp"

namespace teleop::waypoints {
namespace {

class Pty : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(openpty(&master_, &slave_, nullptr, nullptr, nullptr), 0); }
  void TearDown() override {
    close(master_);
    close(slave_);
  }
  termios settings() const {
    termios t{};
    EXPECT_EQ(tcgetattr(slave_, &t), 0);
    return t;
  }
  static bool same(const termios& a, const termios& b) {
    return a.c_iflag == b.c_iflag && a.c_oflag == b.c_oflag && a.c_cflag == b.c_cflag &&
           a.c_lflag == b.c_lflag && std::memcmp(a.c_cc, b.c_cc, sizeof a.c_cc) == 0;
  }
  int master_ = -1, slave_ = -1;
};

TEST_F(Pty, IsRawWhileItLivesAndRestoredAfter) {
  const termios before = settings();
  ASSERT_NE(before.c_lflag & ICANON, 0u);
  {
    const RawTerminal raw(slave_, slave_);
    const termios during = settings();
    EXPECT_EQ(during.c_lflag & (ICANON | ECHO), 0u);
    EXPECT_NE(during.c_lflag & ISIG, 0u) << "Ctrl-C must still signal";
    EXPECT_EQ(during.c_cc[VMIN], 0);
    EXPECT_EQ(during.c_cc[VSUSP], _POSIX_VDISABLE) << "Ctrl-Z would stop it raw";
    EXPECT_EQ(during.c_cc[VQUIT], _POSIX_VDISABLE) << "Ctrl-\\ would dump core raw";
    EXPECT_EQ(during.c_cc[VINTR], before.c_cc[VINTR]);
    EXPECT_TRUE(raw.write("screen"));
  }
  EXPECT_TRUE(same(settings(), before));
  char buf[256] = {};
  const ssize_t n = read(master_, buf, sizeof buf - 1);
  ASSERT_GT(n, 0);
  const std::string out(buf, static_cast<std::size_t>(n));
  EXPECT_EQ(out, "\x1b[?1049h\x1b[?25lscreen\x1b[?25h\x1b[?1049l");
}

TEST_F(Pty, IsRestoredWhenAnExceptionLeavesItsScope) {
  const termios before = settings();
  try {
    const RawTerminal raw(slave_, slave_);
    throw std::runtime_error("boom");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(same(settings(), before));
}

TEST(RawTerminal, RefusesAnInputThatIsNotATerminal) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  try {
    const RawTerminal raw(fds[0], fds[1]);
    ADD_FAILURE() << "a pipe was taken for a terminal";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), ("the input (fd " + std::to_string(fds[0]) +
                            ") is not a terminal: this tool is interactive, run it in a terminal")
                               .c_str());
  }
  close(fds[0]);
  close(fds[1]);
}

}  // namespace
}  // namespace teleop::waypoints
