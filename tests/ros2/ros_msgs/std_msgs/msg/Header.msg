# The fields of ROS 2's std_msgs/Header (Humble, Jazzy), which teleop_msgs uses.
builtin_interfaces/Time stamp
string frame_id
