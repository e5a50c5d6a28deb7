// SIGTERM before the first poll ends the process at once (with the code given at install),
// except while a ShutdownDeferral holds: then at the deferral's end. Each case runs in a
// child process, since it ends that process.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <functional>
#include <string>

#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"

namespace teleop {
namespace {

/// Runs `child` in a forked process; its exit status as the parent sees it. What the child
/// writes to the file descriptor it is given ends up in `said`.
int status_of(const std::function<void(int)>& child, std::string* said = nullptr) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1]);
    ::_exit(99);  // the child was expected to end before this
  }
  ::close(fds[1]);
  char buffer[64];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) {
    if (said) said->append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(ShutdownBeforeTheFirstPoll, EndsTheProcessAtOnceWithTheGivenCode) {
  const int status = status_of([](int) {
    install_shutdown_handlers("test", 7);
    std::raise(SIGTERM);
    ::_exit(0);  // not reached: the handler exits
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7);
}

TEST(ShutdownBeforeTheFirstPoll, WaitsForADeferralThenEnds) {
  std::string said;
  const int status = status_of(
      [](int out) {
        install_shutdown_handlers("test", 5);
        {
          const ShutdownDeferral writing;
          std::raise(SIGINT);
          (void)!::write(out, "still writing", 13);  // the file is finished first
        }
        (void)!::write(out, ", then on", 9);  // not reached: the deferral's end exits
        ::_exit(21);
      },
      &said);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 5);
  EXPECT_EQ(said, "still writing");
}

TEST(ShutdownAfterTheFirstPoll, OnlySetsTheFlag) {
  const int status = status_of([](int) {
    install_shutdown_handlers("test", 5);
    if (shutdown_requested()) ::_exit(30);
    std::raise(SIGTERM);
    { const ShutdownDeferral writing; }
    ::_exit(wait_for_shutdown(kNsPerS) ? 0 : 31);
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ShutdownBeforeTheFirstPoll, RequestShutdownFromInsideDoesNotEndTheProcess) {
  const int status = status_of([](int) {
    install_shutdown_handlers("test", 5);
    request_shutdown();
    { const ShutdownDeferral writing; }
    ::_exit(shutdown_requested() ? 0 : 40);
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace teleop
