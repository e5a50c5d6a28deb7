# teleop/hand/command (ROS 2 topic /teleop/hand/command): the mapper's setpoints for the hand.
# Units: SI (m, rad, s) unless a field says otherwise.

# mode: the mapping in effect for this sample
uint8 MODE_JOINT=0
uint8 MODE_POSE=1
uint8 MODE_GESTURE=2
uint8 MODE_DIRECT=3

std_msgs/Header header          # stamp: when this sample was made (CLOCK_REALTIME); frame_id: ""
uint64 seq                      # per publisher, starts at 0, +1 per sample
int64 origin_stamp_ns           # ns since the epoch: stamp of the glove sample this one derives from
string<=64 source               # publishing component instance, e.g. "mapper@local"
uint8 mode                      # MODE_*
int32 grasp_type                # GT: 0 none, 1..9 paper 1 grasp types; gesture id for paper 2
float64 progress                # grasp progress in [0, 1] (pose mapping k, or paper 2's p)
float64[9] alpha                # fuzzy memberships, TIe..disk; 0 when not computed
float64[<=32] joints            # joint setpoints in rad (SAH: 13) or motor commands 0..1 (ADAPT: 12)
