# teleop/glove (ROS 2 topic /teleop/glove): one sample of the data glove.
# Units: SI (m, rad, s) unless a field says otherwise.

# model: the glove and what its values are
uint8 GLOVE_CYBERGLOVE_RAW22=0  # CyberGlove: 22 raw sensor counts, 1..255
uint8 GLOVE_JOINT_ANGLES20=1    # 20 glove joint angles in rad (Manus-like)
uint8 GLOVE_CYBERGLOVE_RAW18=2  # CyberGlove without DIP sensors: 18 raw counts, 1..255 (channels 8, 12, 16, 20 absent)

std_msgs/Header header          # stamp: when this sample was made (CLOCK_REALTIME); frame_id: ""
uint64 seq                      # per publisher, starts at 0, +1 per sample
int64 origin_stamp_ns           # ns since the epoch: stamp of the operator sample this one derives from
string<=64 source               # publishing component instance, e.g. "glove@local"
uint8 model                     # GLOVE_*
float64[<=32] values            # sensor values, as model says
int32 performed                 # what a synthetic operator performs (grasp type or gesture id), -1 when unknown
