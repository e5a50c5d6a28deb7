find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' own code (not the libraries and executables they test, which keep the build's
# flags) at -O1: test files are more than half of a clean build's compile time, and -O1 cuts
# theirs by about 30 % (hand_server_core_test 10.6 -> 7.8 s, lab_workflow_test 13.8 -> 9.4 s)
# while what runs under test is built as a user builds it. Empty: the build's own flags.
set(TELEOP_TEST_OPTIMIZE "-O1" CACHE STRING "Optimization flag of the test files (empty: the build type's)")

# teleop_test(NAME SOURCES ... LIBS ... [TIMEOUT s] [COST c] [LABELS ...]): one GoogleTest
# executable per test file. COST orders ctest -j: the costliest start first, so that a long
# test does not begin last and run alone (a clean clone has no timing history for ctest to
# go by). Unit tests join the target `unit_tests` (what the sanitizer pass builds).
function(teleop_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main teleop::warnings
                        ${ARG_LIBS})
  if(TELEOP_TEST_OPTIMIZE AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_options(${name} PRIVATE ${TELEOP_TEST_OPTIMIZE})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  if(NOT ARG_LABELS)
    get_filename_component(ARG_LABELS ${CMAKE_CURRENT_SOURCE_DIR} NAME)  # unit, integration
  endif()
  set(props TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  endif()
  if(ARG_COST)
    list(APPEND props COST ${ARG_COST})
  endif()
  list(APPEND props ${ARG_PROPERTIES})  # more ctest properties, e.g. RUN_SERIAL TRUE
  if(ARG_LABELS STREQUAL "unit")
    set_property(GLOBAL APPEND PROPERTY TELEOP_UNIT_TESTS ${name})
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}."
    PROPERTIES ${props}
               SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    DISCOVERY_TIMEOUT 30)
endfunction()

if(TELEOP_UNIT_TESTS)
  add_subdirectory(unit)
endif()
get_property(teleop_unit_tests GLOBAL PROPERTY TELEOP_UNIT_TESTS)
add_custom_target(unit_tests DEPENDS ${teleop_unit_tests})
add_subdirectory(integration)
add_subdirectory(ros2)
add_subdirectory(ros2_control)
add_subdirectory(netns)
add_subdirectory(browser)
add_subdirectory(xr)
add_subdirectory(bench)
add_subdirectory(vcan)
add_subdirectory(config_reference)
