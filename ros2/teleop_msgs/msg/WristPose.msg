# teleop/wrist (ROS 2 topic /teleop/wrist): the operator's wrist pose and dead-man switch.
# Units: SI (m, rad, s) unless a field says otherwise.

std_msgs/Header header          # stamp: when this sample was made (CLOCK_REALTIME); frame_id: ""
uint64 seq                      # per publisher, starts at 0, +1 per sample
int64 origin_stamp_ns           # ns since the epoch: stamp of the operator sample this one derives from
string<=64 source               # publishing component instance, e.g. "tracker@local"
geometry_msgs/Pose pose         # tracker frame: position in m, unit quaternion
bool deadman                    # dead-man switch held
