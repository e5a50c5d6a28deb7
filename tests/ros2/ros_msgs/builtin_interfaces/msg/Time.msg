# The fields of ROS 2's builtin_interfaces/Time (Humble, Jazzy), which teleop_msgs uses.
int32 sec        # s since the epoch
uint32 nanosec   # 0..999999999
