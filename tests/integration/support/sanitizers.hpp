#pragma once
// TELEOP_TEST_UNDER_ASAN: defined when this test is built with AddressSanitizer. g++ says so
// with __SANITIZE_ADDRESS__, clang++-14 only through __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define TELEOP_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TELEOP_TEST_UNDER_ASAN 1
#endif
#endif
