# Benchmarks (Google Benchmark): timing figures are printed here, never asserted in tests.
#   ninja -C build bench && build/tests/bench/teleop-bench-mapping
#                           build/tests/bench/teleop-bench-kinematics
find_package(benchmark REQUIRED)

add_executable(teleop-bench-mapping mapping_bench.cpp)
target_link_libraries(teleop-bench-mapping PRIVATE teleop::mapping teleop::synthetic
                      benchmark::benchmark benchmark::benchmark_main teleop::warnings)
set_target_properties(teleop-bench-mapping PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)

# The DDS floor of deploy/bench.sh: one hop with the pipeline's own classes and QoS files.
add_executable(teleop-bench-floor floor_bench.cpp)
target_link_libraries(teleop-bench-floor PRIVATE teleop::app teleop::dds teleop::warnings)
set_target_properties(teleop-bench-floor PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)

# Paper 2: classification against libsvm's svm_predict, playback, direct mapping, training.
#   build/tests/bench/teleop-bench-learned
add_executable(teleop-bench-learned learned_bench.cpp)
target_link_libraries(teleop-bench-learned PRIVATE teleop::gesture teleop::config teleop::synthetic
                      benchmark::benchmark teleop::warnings)
set_target_properties(teleop-bench-learned PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)

add_executable(teleop-bench-kinematics kinematics_bench.cpp)
target_link_libraries(teleop-bench-kinematics PRIVATE teleop::kinematics
                      benchmark::benchmark benchmark::benchmark_main teleop::warnings)
set_target_properties(teleop-bench-kinematics PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)

# The camera wrist tracker (docs/camera-tracker.md): tracking error and per-frame cost on a
# SIMULATED video rendered in memory. Prints its figures; not a Google Benchmark.
#   build/tests/bench/teleop-bench-camera
add_executable(teleop-bench-camera camera_bench.cpp)
target_link_libraries(teleop-bench-camera PRIVATE teleop::camera CLI11::CLI11 teleop::warnings)
set_target_properties(teleop-bench-camera PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)

add_custom_target(bench DEPENDS teleop-bench-mapping teleop-bench-learned teleop-bench-kinematics
                  teleop-bench-floor teleop-bench-camera)

# The floor's baseline: the smallest Fast DDS pair (plain DDS-layer API, default QoS,
# best-effort or --reliable), the same type and size, the floor's CSV (deploy/bench.sh).
add_executable(teleop-bench-rawpair rawpair_bench.cpp)
target_link_libraries(teleop-bench-rawpair PRIVATE teleop::app teleop::idl teleop::core fastrtps
                      teleop::warnings)
set_target_properties(teleop-bench-rawpair PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)
add_dependencies(bench teleop-bench-rawpair)

# The Dynamixel bus budget (docs/dynamixel.md): the wire time computed from the codec's bytes,
# the host time of a real DynamixelHand cycle measured over the SIMULATED chain on a pty.
# Prints its figures; not a Google Benchmark.
#   build/tests/bench/teleop-bench-dynamixel
add_executable(teleop-bench-dynamixel dynamixel_bench.cpp)
target_link_libraries(teleop-bench-dynamixel PRIVATE teleop::dynamixel teleop::config yaml-cpp
                      CLI11::CLI11 teleop::warnings)
target_compile_definitions(teleop-bench-dynamixel PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(teleop-bench-dynamixel PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)
add_dependencies(bench teleop-bench-dynamixel)

# The hand backends against their SIMULATED hardware (docs/bench.md, "Hand backends"):
# operator sample -> hardware and command -> teleop/hand/state, per backend and rate.
#   build/tests/bench/teleop-bench-hand-backends [--duration S] [--backends can,dynamixel,...]
add_executable(teleop-bench-hand-backends hand_backends_bench.cpp)
target_link_libraries(teleop-bench-hand-backends PRIVATE teleop::dds teleop::config teleop::hand_sim
                      teleop::dynamixel teleop::can teleop::idl_ros2_std fastrtps CLI11::CLI11
                      teleop::warnings)
target_compile_definitions(teleop-bench-hand-backends PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           TELEOP_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set_target_properties(teleop-bench-hand-backends PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/bench)
add_dependencies(teleop-bench-hand-backends teleop-hand-server teleop-ros2-control-sim)
add_dependencies(bench teleop-bench-hand-backends)
