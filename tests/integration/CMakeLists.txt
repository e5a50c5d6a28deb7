# Integration tests: the real executables over real Fast DDS on this machine.
add_library(teleop_test_support STATIC support/process.cpp)
target_include_directories(teleop_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(teleop_test_support PUBLIC
  TELEOP_BIN_DIR="${CMAKE_BINARY_DIR}/bin" TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(teleop_test_support PUBLIC GTest::gtest PRIVATE teleop::warnings)

set(components teleop-glove teleop-tracker teleop-mapper teleop-hand-server teleop-hand-sim
               teleop-arm-server teleop-map teleop-monitor)

teleop_test(integration_pipeline SOURCES pipeline_test.cpp
  LIBS teleop_test_support teleop::dds LABELS integration TIMEOUT 60)
add_dependencies(integration_pipeline ${components})

teleop_test(integration_lifecycle SOURCES lifecycle_test.cpp
  LIBS teleop_test_support LABELS integration TIMEOUT 30)
add_dependencies(integration_lifecycle ${components})

teleop_test(integration_map SOURCES map_test.cpp
  LIBS teleop_test_support teleop::mapping LABELS integration TIMEOUT 30)
add_dependencies(integration_map ${components})

teleop_test(integration_demo SOURCES demo_test.cpp
  LIBS teleop_test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 90)
add_dependencies(integration_demo ${components})

teleop_test(integration_delay SOURCES delay_test.cpp
  LIBS teleop_test_support teleop::dds LABELS integration TIMEOUT 60)
add_dependencies(integration_delay ${components})

teleop_test(integration_hand_faults SOURCES hand_faults_test.cpp
  LIBS teleop_test_support teleop::dds LABELS integration TIMEOUT 60)
add_dependencies(integration_hand_faults ${components})

teleop_test(integration_mapper_equivalence SOURCES mapper_equivalence_test.cpp
  LIBS teleop_test_support teleop::dds teleop::synthetic LABELS integration TIMEOUT 60)
add_dependencies(integration_mapper_equivalence ${components})
