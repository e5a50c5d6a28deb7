# teleop-xr from a real browser (docs/xr.md): headless Chromium (Debian chromium and
# chromium-driver, driven by python3-selenium) with Meta's WebXR emulation runtime, npm iwer,
# pinned by package-lock.json and installed here by deploy/setup.sh (npm ci). Without them the
# browser tests are SKIPPED (reported as not run, never passed); the gate tests need none.
# One test runs the pipeline from the headset (mapper, hand server, SIMULATED SAH hand, arm).
# Run alone with ctest -L xr.
teleop_test(integration_xr SOURCES xr_browser_test.cpp
  LIBS teleop_test_support teleop::dds teleop::xr nlohmann_json::nlohmann_json
  TIMEOUT 300 COST 120 LABELS xr
  # A browser beside teleop-xr.
  PROPERTIES PROCESSORS 2)
target_include_directories(integration_xr PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/xr)
add_dependencies(integration_xr teleop-xr teleop-mapper teleop-hand-server teleop-hand-sim teleop-arm-server)
# deploy/demo.sh --xr, the pipeline from the emulated headset, and its scenario
# (tests/xr/demo_scenario.json) checked against posed_hand.hpp.
teleop_test(integration_demo_xr SOURCES demo_xr_test.cpp
  LIBS teleop_test_support teleop::xr nlohmann_json::nlohmann_json
  TIMEOUT 240 COST 60 LABELS xr
  PROPERTIES PROCESSORS 2)
target_include_directories(integration_demo_xr PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/xr)
add_dependencies(integration_demo_xr teleop-xr teleop-mapper teleop-hand-server teleop-hand-sim
                 teleop-arm-server teleop-monitor)
