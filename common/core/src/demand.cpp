#include "teleop/core/demand.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace teleop::detail {

void demand_failed(const char* file, int line, const char* condition,
                   const char* message) noexcept {
  char buffer[1024];
  const int n =
      condition != nullptr
          ? std::snprintf(buffer, sizeof buffer, "%s:%d: demand failed: %s: %s\n", file, line,
                          condition, message)
          : std::snprintf(buffer, sizeof buffer, "%s:%d: unreachable: %s\n", file, line, message);
  if (n > 0) {
    const auto size = static_cast<std::size_t>(n) < sizeof buffer ? static_cast<std::size_t>(n)
                                                                  : sizeof buffer - 1;
    // stderr may be buffered or locked by the thread that failed; write(2) is neither.
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, buffer, size);
  }
  std::abort();
}

}  // namespace teleop::detail
