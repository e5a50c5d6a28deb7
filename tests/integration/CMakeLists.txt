# Integration tests: the real executables over real Fast DDS on this machine.
add_library(teleop_test_support STATIC support/process.cpp)
target_include_directories(teleop_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(teleop_test_support PUBLIC
  TELEOP_BIN_DIR="${CMAKE_BINARY_DIR}/bin" TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(teleop_test_support PUBLIC GTest::gtest PRIVATE teleop::warnings)

set(components teleop-glove teleop-tracker teleop-mapper teleop-hand-server teleop-hand-sim
               teleop-arm-server teleop-map teleop-monitor teleop-record
               teleop-calibrate teleop-train teleop-eval)
list(APPEND components teleop-waypoints teleop-collect teleop-dataset teleop-dynamixel-sim)

# integration_test(NAME SOURCE TIMEOUT LIBS... [PROPERTIES prop value...]): a test that
# starts the executables, so it depends on all of them being built. Its COST (the ctest -j
# order) is its timeout: the long ones start first, beside the many short unit tests.
function(integration_test name source timeout)
  cmake_parse_arguments(ARG "" "" "PROPERTIES" ${ARGN})
  teleop_test(${name} SOURCES ${source} LIBS teleop_test_support ${ARG_UNPARSED_ARGUMENTS}
              TIMEOUT ${timeout} COST ${timeout} PROPERTIES ${ARG_PROPERTIES})
  add_dependencies(${name} ${components})
endfunction()

integration_test(integration_pipeline pipeline_test.cpp 60 teleop::dds)
integration_test(integration_lifecycle lifecycle_test.cpp 30)
integration_test(integration_refusal refusal_test.cpp 300)
integration_test(integration_map map_test.cpp 30 teleop::mapping)
integration_test(integration_demo demo_test.cpp 90 nlohmann_json::nlohmann_json)
# The demo on every robot of config/ and every backend that fits it (SIMULATED stand-ins).
integration_test(integration_demo_backends demo_backends_test.cpp 180 nlohmann_json::nlohmann_json)
add_dependencies(integration_demo_backends teleop-ros2-control-sim)
# deploy/soak.sh for one minute at 100 Hz, and its refusals.
integration_test(integration_soak soak_test.cpp 180 nlohmann_json::nlohmann_json)
integration_test(integration_delay delay_test.cpp 60 teleop::dds)
integration_test(integration_hand_faults hand_faults_test.cpp 60 teleop::dds)
integration_test(integration_hand_restart hand_restart_test.cpp 60 teleop::dds)
# Paper 2 on the ADAPT hand profile (docs/hands.md), and a hand of another profile refused.
integration_test(integration_adapt_hand adapt_hand_test.cpp 90 teleop::dds nlohmann_json::nlohmann_json)
# The hand server's dynamixel backend on the SIMULATED LEAP Hand over a pty (docs/dynamixel.md).
integration_test(integration_dynamixel_server dynamixel_server_test.cpp 90 teleop::dds teleop::config)
# Paper 2's "a new hand needs only new waypoints" on the SIMULATED 12-servo ADAPT-style chain:
# teleop-waypoints records them there, the gesture mapping plays them there (docs/dynamixel.md).
integration_test(integration_dynamixel_waypoints dynamixel_waypoints_test.cpp 90 teleop::dds
                 teleop::config teleop::gesture teleop::waypoints util)
integration_test(integration_mapper_equivalence mapper_equivalence_test.cpp 60 teleop::dds teleop::synthetic)
integration_test(integration_session session_test.cpp 120 teleop::session teleop::config teleop::synthetic)
# MCAP sessions (docs/foxglove.md): read back by the project's reader and, with Node.js and
# tests/mcap/'s packages, by the MCAP project's own reader (SKIPPED without them).
integration_test(integration_mcap mcap_test.cpp 120 teleop::session)
integration_test(integration_mcap_foxglove mcap_foxglove_test.cpp 120 teleop::session nlohmann_json::nlohmann_json)
# Real glove inputs against stand-ins: a simulated CyberGlove on a pseudo-terminal, UDP
# glove datagrams (docs/cyberglove.md, docs/glove-udp.md).
integration_test(integration_glove_devices glove_devices_test.cpp 120 teleop::dds teleop::gloves util)
# Glove and wrist sources check what they publish (replay of bad values, --inspect), and glove
# sources cap a flood of glove datagrams at their rate.
integration_test(integration_glove_sources glove_sources_test.cpp 120 teleop::dds teleop::gloves teleop::session)
# The bench's loaded variant keeps every core busy on purpose: a CI run at -j4 lost the
# secured demo and the vcan VM test that ran beside its busy loops. Its test runs them at
# nice 19 (TELEOP_BENCH_HOG_NICE), so that it can run beside the others.
integration_test(integration_bench bench_test.cpp 300 nlohmann_json::nlohmann_json)
add_dependencies(integration_bench teleop-bench-floor teleop-bench-mapping)
# The bench trains from SIMULATED labelled data sets (teleop-dataset simulate).
add_dependencies(integration_bench teleop-dataset)
# The floor's baseline beside it: the raw Fast DDS pair.
add_dependencies(integration_bench teleop-bench-rawpair teleop-bench-camera)

# DDS Security (docs/security.md): teleop-test-commander stands in for whoever tries to
# command the hand; the test generates its certificates with deploy/security/.
add_executable(teleop-test-commander support/commander.cpp)
target_link_libraries(teleop-test-commander PRIVATE teleop::app teleop::dds teleop::warnings)
set_target_properties(teleop-test-commander PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
integration_test(integration_security security_test.cpp 120 nlohmann_json::nlohmann_json teleop::dds)
add_dependencies(integration_security teleop-test-commander)
target_compile_definitions(integration_security PRIVATE
  TELEOP_TEST_COMMANDER="$<TARGET_FILE:teleop-test-commander>")
integration_test(integration_learned learned_test.cpp 900 teleop::dds teleop::config teleop::gesture
                 teleop::synthetic teleop::evaluation)
integration_test(integration_arm arm_test.cpp 120 teleop::dds teleop::config)
# 220 000 paced writes: 60 s on a quiet machine, 93 to 117 s beside two busy loops.
integration_test(integration_monitor_memory monitor_memory_test.cpp 180 teleop::dds nlohmann_json::nlohmann_json)
integration_test(integration_kill_matrix kill_matrix_test.cpp 120 teleop::dds)
# Two command sources on one domain: exclusive ownership of the command topics (docs/qos.md).
integration_test(integration_ownership ownership_test.cpp 120 teleop::dds)
# Paper 2 on labelled data sets (docs/dataset.md): teleop-dataset, teleop-train --data, teleop-eval --data.
integration_test(integration_dataset dataset_test.cpp 120 teleop::gesture)
add_dependencies(integration_dataset teleop-dataset)
# teleop-waypoints under a pseudo-terminal against the SIMULATED ADAPT hand (docs/waypoints.md).
integration_test(integration_waypoints waypoints_test.cpp 120 teleop::dds teleop::config teleop::gesture
                 teleop::synthetic teleop::waypoints util)
# Paper 2's lab workflow end to end: teleop-collect with scripted operators, teleop-train,
# teleop-eval leave-one-operator-out, the mapper on the trained models, the SIMULATED ADAPT hand.
integration_test(integration_lab_workflow lab_workflow_test.cpp 300 teleop::dds teleop::config teleop::gesture util)
add_dependencies(integration_lab_workflow teleop-collect)
# A physical dead-man switch for teleop-tracker (docs/deadman.md): a FIFO stands in for the input device.
integration_test(integration_deadman deadman_test.cpp 60 teleop::dds)
# Paper 2's wrist tracker from a camera (docs/camera-tracker.md): a video the test renders of a
# SIMULATED wrist band on a known trajectory, tracked by teleop-tracker --source camera --video.
# The test writes its video with OpenCV's VideoWriter itself.
integration_test(integration_camera_tracker camera_tracker_test.cpp 60 teleop::dds teleop::camera
                 teleop_opencv_videoio)
# teleop-monitor --http, the live web view (docs/webview.md): /snapshot, /events, GET only.
integration_test(integration_webview webview_test.cpp 60 nlohmann_json::nlohmann_json)
