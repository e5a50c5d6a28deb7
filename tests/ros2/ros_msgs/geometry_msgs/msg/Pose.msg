# The fields of ROS 2's geometry_msgs/Pose (Humble, Jazzy), which teleop_msgs uses.
Point position
Quaternion orientation
