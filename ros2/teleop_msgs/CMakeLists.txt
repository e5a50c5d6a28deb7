# teleop_msgs: the ROS 2 interface package of teleop-dds's ROS 2 mode (docs/ros2.md).
# Built by a lab in its colcon workspace (ROS 2 Humble or Jazzy), not by teleop-dds's build.
cmake_minimum_required(VERSION 3.8)
project(teleop_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/GloveSample.msg
  msg/WristPose.msg
  msg/HandCommand.msg
  msg/ArmCommand.msg
  msg/HandState.msg
  msg/ArmState.msg
  msg/CollectPrompt.msg
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
