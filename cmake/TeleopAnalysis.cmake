# Builds for dynamic analysis, each in a build tree of its own (deploy/fuzz.sh, deploy/tsan.sh).
#
# TELEOP_FUZZ: libFuzzer targets of the parsers (tests/fuzz/), with AddressSanitizer and
# UndefinedBehaviorSanitizer; clang++-14 only (libFuzzer is part of clang's runtime). With
# TELEOP_SANITIZE too, one tree holds the sanitized tests and the fuzz targets (deploy/test.sh:
# everything gets the coverage instrumentation, which costs the tests little).
# TELEOP_TSAN: ThreadSanitizer on everything built here (Fast DDS itself is Debian's,
# uninstrumented: tests/tsan.supp says which of its frames are suppressed, and why).
option(TELEOP_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang++-14)" OFF)
option(TELEOP_TSAN "Build with ThreadSanitizer" OFF)

if(TELEOP_FUZZ AND TELEOP_TSAN)
  message(FATAL_ERROR "TELEOP_FUZZ and TELEOP_TSAN need separate build trees")
endif()
if(TELEOP_TSAN AND TELEOP_SANITIZE)
  message(FATAL_ERROR "TELEOP_SANITIZE (ASan) cannot be combined with TELEOP_TSAN")
endif()

if(TELEOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14)
    message(FATAL_ERROR "TELEOP_FUZZ needs clang++-14 (-DCMAKE_CXX_COMPILER=clang++-14), "
                        "got ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
  endif()
  # Libraries get the coverage instrumentation without libFuzzer's main(); the fuzz targets
  # link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
  # C++ only: the vcan self-test (tests/vcan) is C, compiled by the system cc.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=fuzzer-no-link>)
  if(NOT TELEOP_SANITIZE)  # else TeleopOptions.cmake adds them
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

if(TELEOP_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
