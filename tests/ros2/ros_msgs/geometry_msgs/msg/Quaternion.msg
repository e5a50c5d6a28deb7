# The fields of ROS 2's geometry_msgs/Quaternion (Humble, Jazzy; their defaults left out), which teleop_msgs uses.
float64 x
float64 y
float64 z
float64 w
