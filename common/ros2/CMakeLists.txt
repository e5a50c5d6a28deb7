# The ROS 2 mode's conversions (docs/ros2.md): the project's types <-> the teleop_msgs wire
# types of idl/ros2/teleop_msgs.idl. Pure code: no DDS entities.
add_library(teleop_ros2 STATIC src/convert.cpp)
add_library(teleop::ros2 ALIAS teleop_ros2)
target_include_directories(teleop_ros2 PUBLIC include)
target_link_libraries(teleop_ros2 PUBLIC teleop::idl teleop::idl_ros2 PRIVATE teleop::warnings)
