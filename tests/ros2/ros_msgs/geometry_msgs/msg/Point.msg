# The fields of ROS 2's geometry_msgs/Point (Humble, Jazzy), which teleop_msgs uses.
float64 x
float64 y
float64 z
