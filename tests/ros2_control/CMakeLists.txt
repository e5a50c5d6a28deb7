# The ros2_control backends (docs/ros2_control.md) against teleop-ros2-control-sim, a
# SIMULATED ros2_control node, over real Fast DDS: label ros2 (ctest -L ros2).
teleop_test(ros2_control_backends SOURCES ros2_control_test.cpp
            LIBS teleop_test_support teleop::ros2_control teleop::idl_ros2_std teleop::hand fastrtps
            TIMEOUT 60 COST 30 LABELS ros2)
add_dependencies(ros2_control_backends teleop-ros2-control-sim)
# teleop-arm-server --hardware (backend ros2_control) against the same SIMULATED node, alone
# and driven by teleop-tracker and teleop-mapper.
teleop_test(arm_server_ros2_control SOURCES arm_server_test.cpp
            LIBS teleop_test_support teleop::dds
            TIMEOUT 90 COST 40 LABELS ros2)
add_dependencies(arm_server_ros2_control teleop-ros2-control-sim teleop-arm-server teleop-mapper
                 teleop-tracker)
# teleop-hand-server with config/hands/sah_ros2_control.yaml (backend ros2_control) against
# the same SIMULATED node: the safety of docs/ros2_control.md, both controllers, and the
# pipeline end to end (glove and wrist -> mapper -> hand and arm servers -> two SIMULATED nodes).
teleop_test(hand_server_ros2_control SOURCES hand_server_test.cpp
            LIBS teleop_test_support teleop::dds teleop::idl_ros2_std fastrtps
            TIMEOUT 90 COST 40 LABELS ros2)
add_dependencies(hand_server_ros2_control teleop-ros2-control-sim teleop-hand-server
                 teleop-arm-server teleop-mapper teleop-tracker teleop-glove)
