#pragma once
// Test support: waiting for a condition, with a deadline and a message naming what did not
// happen. Header-only, so that unit tests (tests/unit) use it as the integration tests do.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string_view>
#include <thread>

namespace teleop::testing {

/// `t` times TELEOP_TEST_TIMEOUT_SCALE (at least 1): tests/vcan runs integration tests under
/// software emulation, several times slower; what a test checks does not change.
inline std::chrono::milliseconds scaled(std::chrono::milliseconds t) {
  const char* s = std::getenv("TELEOP_TEST_TIMEOUT_SCALE");
  const double k = s != nullptr ? std::max(1.0, std::atof(s)) : 1.0;
  return std::chrono::milliseconds(static_cast<long long>(static_cast<double>(t.count()) * k));
}

/// Polls `pred` every 10 ms until it holds or scaled(`timeout`) passes; returns pred().
/// (The poll's sleep is the one a condition wait needs, not a fixed wait.)
template <typename Pred>
bool eventually(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + scaled(timeout);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the poll, not a fixed wait
  }
  return true;
}

/// The tests' wait for a condition: eventually(), as an assertion result naming what did not
/// happen and within how long, e.g.
///   ASSERT_TRUE(wait_until([&] { return r.matched() >= 1; }, 10s, "the mapper matched"));
/// Tests wait for what they need this way, never for a fixed time.
template <typename Pred>
::testing::AssertionResult wait_until(Pred pred, std::chrono::milliseconds timeout,
                                      std::string_view what) {
  if (eventually(pred, timeout)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "did not happen within " << scaled(timeout).count() << " ms: " << what;
}

}  // namespace teleop::testing
