<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>teleop_msgs</name>
  <version>0.1.0</version>
  <description>
    The topics of teleop-dds as ROS 2 messages: glove, wrist, hand and arm commands and
    states, and the data collector's prompt. The wire types of teleop-dds's ROS 2 mode
    (docs/ros2.md in the teleop-dds repository).
  </description>
  <maintainer email="teleop-dds@example.org">teleop-dds</maintainer>
  <license>Same as teleop-dds</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
