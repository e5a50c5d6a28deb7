cmake_minimum_required(VERSION 3.22)
project(teleop_dds VERSION 0.1.0 LANGUAGES CXX)

# Build options -------------------------------------------------------------
option(TELEOP_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(TELEOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TELEOP_BUILD_TESTS "Build the unit and integration tests" ON)
# OFF: every test but the unit tests (deploy/test.sh's normal tree: its sanitizer tree builds
# and runs the unit tests, under AddressSanitizer + UndefinedBehaviorSanitizer).
option(TELEOP_UNIT_TESTS "Build the unit tests (with TELEOP_BUILD_TESTS)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Every executable lands in <build>/bin (the public contract, docs/interfaces.md).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Dependencies, all from Debian packages (deploy/setup.sh installs them) ---
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)  # libsvm-dev: paper 2 SVM training and reference
find_program(FASTDDSGEN fastddsgen REQUIRED)

include(cmake/TeleopOptions.cmake)
include(cmake/TeleopAnalysis.cmake)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(components)

if(TELEOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TELEOP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
