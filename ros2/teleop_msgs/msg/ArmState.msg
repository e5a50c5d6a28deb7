# teleop/arm/state (ROS 2 topic /teleop/arm/state): the arm server's state.
# Units: SI (m, rad, s) unless a field says otherwise.

# status: the arm server's state machine
uint8 ARM_NO_COMMAND=0          # no valid command yet: holding the start configuration
uint8 ARM_TRACKING=1            # engaged, following the target
uint8 ARM_HOLDING=2             # dead-man released: decelerating, then holding
uint8 ARM_STALE_COMMAND=3       # command deadline, timeout or writer liveliness lost: decelerating, then holding
uint8 ARM_FAULT=4               # reserved for a real arm's driver errors

std_msgs/Header header          # stamp: when this sample was made (CLOCK_REALTIME); frame_id: ""
uint64 seq                      # per publisher, starts at 0, +1 per sample
int64 origin_stamp_ns           # ns since the epoch: origin stamp of the command applied
string<=64 source               # publishing component instance, e.g. "arm-server@local"
uint8 status                    # ARM_*
uint64 applied_command_seq      # seq of the command applied
float64[<=16] joints            # joint positions in rad
geometry_msgs/Pose ee_pose      # end-effector (flange) pose in the arm base frame
geometry_msgs/Pose target       # the target being followed (the applied command's; ee_pose before any)
float64[<=16] joint_velocities  # rad/s
float64 manipulability          # sqrt(det(J J^T)) at the joints
uint64 refused_commands         # commands refused (non-finite, non-unit, outside the workspace), since start
uint64 joint_limit_events       # times a joint was stopped at its position limit (rising edges), since start
uint64 velocity_limit_events    # times joint speeds were scaled to their limits (rising edges), since start
uint64 singularity_events       # times manipulability fell below the threshold (rising edges), since start
string<=64 command_source       # source of the command writer whose commands are applied; "" before any
uint32 command_writers          # command writers matched on teleop/arm/command; more than 1: the others are ignored
