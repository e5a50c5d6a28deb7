# The ROS 2 mode (docs/ros2.md), label ros2: ctest -L ros2.
#  - ros2_check_interfaces: the .msg files, idl/ros2/teleop_msgs.idl and idl/teleop.idl agree
#    field by field; ros2_check_interfaces_selftest: the checker finds each way of breaking them.
#  - ros2_cyclone: a Cyclone DDS reader, its types compiled by idlc from IDL that
#    msg_to_idl.py derives from the .msg files, receives every topic from the project's
#    writers and the real components in the ROS 2 mode, and publishes glove samples to the
#    project's reader. Without cyclonedds-dev it exits 77 (SKIPPED), never passes.
if(EXISTS /usr/bin/python3)
  set(ros2_python3 /usr/bin/python3)
else()
  set(ros2_python3 python3)
endif()
add_test(NAME ros2_check_interfaces
  COMMAND ${ros2_python3} ${PROJECT_SOURCE_DIR}/ros2/tools/check_interfaces.py)
add_test(NAME ros2_check_interfaces_selftest
  COMMAND ${ros2_python3} ${CMAKE_CURRENT_SOURCE_DIR}/check_interfaces_test.py)
set_tests_properties(ros2_check_interfaces ros2_check_interfaces_selftest PROPERTIES
  LABELS ros2 TIMEOUT 60)

find_package(CycloneDDS CONFIG QUIET)
find_program(TELEOP_IDLC idlc)  # cyclonedds-tools
if(NOT CycloneDDS_FOUND OR NOT TELEOP_IDLC)
  message(STATUS "cyclonedds-dev or idlc not found: ros2_cyclone will be SKIPPED (deploy/setup.sh installs it)")
  add_test(NAME ros2_cyclone
    COMMAND sh -c "echo 'cyclonedds-dev or cyclonedds-tools (idlc) is not installed (deploy/setup.sh): no Cyclone DDS reader to test with'; exit 77")
  set_tests_properties(ros2_cyclone PROPERTIES LABELS ros2 SKIP_RETURN_CODE 77)
  return()
endif()

enable_language(C)  # the reader is C, as idlc generates

# The .msg files (teleop_msgs and the standard messages it uses) -> DDS IDL -> C, at build time.
set(ros2_msg_packages ${PROJECT_SOURCE_DIR}/ros2/teleop_msgs
    ${CMAKE_CURRENT_SOURCE_DIR}/ros_msgs/builtin_interfaces
    ${CMAKE_CURRENT_SOURCE_DIR}/ros_msgs/std_msgs
    ${CMAKE_CURRENT_SOURCE_DIR}/ros_msgs/geometry_msgs)
file(GLOB ros2_msg_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ros2/teleop_msgs/msg/*.msg
     ${CMAKE_CURRENT_SOURCE_DIR}/ros_msgs/*/msg/*.msg)
set(cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
add_custom_command(
  OUTPUT ${cyc_dir}/teleop_msgs_ros.idl
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cyc_dir}
  COMMAND ${ros2_python3} ${PROJECT_SOURCE_DIR}/ros2/tools/msg_to_idl.py
          --out ${cyc_dir}/teleop_msgs_ros.idl ${ros2_msg_packages}
  DEPENDS ${ros2_msg_files} ${PROJECT_SOURCE_DIR}/ros2/tools/msg_to_idl.py
          ${PROJECT_SOURCE_DIR}/ros2/tools/interfaces.py
  COMMENT "msg_to_idl.py: teleop_msgs .msg -> Cyclone IDL"
  VERBATIM)
add_custom_command(
  OUTPUT ${cyc_dir}/teleop_msgs_ros.c ${cyc_dir}/teleop_msgs_ros.h
  COMMAND ${TELEOP_IDLC} -x final -o ${cyc_dir} ${cyc_dir}/teleop_msgs_ros.idl
  DEPENDS ${cyc_dir}/teleop_msgs_ros.idl
  COMMENT "idlc teleop_msgs_ros.idl"
  VERBATIM)
add_executable(teleop-test-cyclone-peer cyclone_peer.c ${cyc_dir}/teleop_msgs_ros.c)
target_include_directories(teleop-test-cyclone-peer PRIVATE ${cyc_dir})
target_link_libraries(teleop-test-cyclone-peer PRIVATE CycloneDDS::ddsc)
set_target_properties(teleop-test-cyclone-peer PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

teleop_test(ros2_cyclone SOURCES cyclone_test.cpp LIBS teleop_test_support teleop::dds
            TIMEOUT 90 COST 90 LABELS ros2 PROPERTIES PROCESSORS 2)  # seven processes at 100 Hz
add_dependencies(ros2_cyclone teleop-test-cyclone-peer teleop-glove teleop-tracker
                 teleop-mapper teleop-hand-server teleop-hand-sim teleop-arm-server)
target_compile_definitions(ros2_cyclone PRIVATE
  TELEOP_CYCLONE_PEER="$<TARGET_FILE:teleop-test-cyclone-peer>")
