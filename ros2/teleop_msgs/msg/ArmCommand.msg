# teleop/arm/command (ROS 2 topic /teleop/arm/command): the mapper's end-effector target.
# Units: SI (m, rad, s) unless a field says otherwise.

std_msgs/Header header          # stamp: when this sample was made (CLOCK_REALTIME); frame_id: ""
uint64 seq                      # per publisher, starts at 0, +1 per sample
int64 origin_stamp_ns           # ns since the epoch: stamp of the wrist sample this one derives from
string<=64 source               # publishing component instance, e.g. "mapper@local"
geometry_msgs/Pose target       # end-effector target in the arm base frame (m, unit quaternion)
bool engaged                    # dead-man held: follow the target; otherwise hold
