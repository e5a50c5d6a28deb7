# teleop/collect/prompt (ROS 2 topic /teleop/collect/prompt): what teleop-collect asks the
# operator to do now; published at every change and at 25 Hz.
# Units: SI (m, rad, s) unless a field says otherwise.

# kind: the protocol step's kind
uint8 COLLECT_CLASSIFIER=0      # a motion of the gesture from the open hand to its closed pose
uint8 COLLECT_PROGRESS=1        # a hold of the gesture at a progress level
uint8 COLLECT_DIRECT=2          # the operator matches the hand's motor setting

# phase: where in the step the operator is
uint8 COLLECT_PREPARE=0         # open the hand and get ready (not recorded in a label)
uint8 COLLECT_MOVE=1            # close the hand in the gesture now (labelled: classifier)
uint8 COLLECT_SETTLE=2          # go to the level and keep still (not labelled)
uint8 COLLECT_HOLD=3            # hold still (labelled: progress, direct)
uint8 COLLECT_MATCH=4           # match the hand's motor setting, then confirm (not labelled)
uint8 COLLECT_PAUSED=5          # the collection is paused
uint8 COLLECT_DONE=6            # the protocol is over

std_msgs/Header header          # stamp: when this sample was made (CLOCK_REALTIME); frame_id: ""
uint64 seq                      # per publisher, starts at 0, +1 per sample
int64 origin_stamp_ns           # ns since the epoch: stamp of the operator sample this one derives from
string<=64 source               # publishing component instance, e.g. "collect@local"
uint32 step                     # the protocol step, from 0
uint32 steps                    # steps in the protocol
uint8 kind                      # COLLECT_CLASSIFIER, COLLECT_PROGRESS, COLLECT_DIRECT
int32 gesture                   # 1 power, 2 semi-power, 3 precision; 0 for a direct step
float64 level                   # progress: 0, 0.2, ..., 1; 0 otherwise
int32 repetition                # from 1
uint8 phase                     # COLLECT_PREPARE .. COLLECT_DONE
float64 phase_s                 # the phase's planned length, s (a match may be confirmed early)
float64 phase_elapsed_s         # how long the phase has run, s
float64[<=12] motors            # direct: the motor setting the hand is driven to (0..1)
