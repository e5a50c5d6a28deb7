# Hand profile: the SAH's 13 joints (config/hands/sah.yaml, paper 1) behind a ros2_control
# stack: a lab's hand driver that exposes the joints' position command interfaces to a
# forward position controller (or a joint trajectory controller) and their positions through
# a joint_state_broadcaster (docs/ros2_control.md, "Connecting your robot"). The joints, limits,
# safe pose and speeds are the SAH profile's; only the hardware: section differs. A lab whose
# hand (an Allegro, a Shadow, its own) runs under ros2_control copies this file, puts its own
# joints, limits and safe pose, and lists its ROS 2 joint names in hardware.ros2_control.joints
# when they are not the profile's. To try it without a hand, against the SIMULATED stand-in:
#
#   build/bin/teleop-ros2-control-sim --joint-states-topic /hand/joint_states \
#     --controller-name hand_position_controller \
#     --joints thumb_base,thumb_abduction,thumb_proximal,thumb_medium,index_abduction,index_proximal,index_medium,middle_abduction,middle_proximal,middle_medium,ring_abduction,ring_proximal,ring_medium &
#   build/bin/teleop-hand-server --hand config/hands/sah_ros2_control.yaml
#
# The profile keys are described in docs/hands.md and config/hands/sah.yaml's header; the
# hardware: section in docs/ros2_control.md and docs/hardware.md.
name: sah_ros2_control
id: 5
units: rad
can_scale: 1.0e-4
safe_pose_speed: 0.5
max_command_rate_hz: 1000
time_constant_ms: 0
modes: [joint, pose]
joints: [thumb_base, thumb_abduction, thumb_proximal, thumb_medium,
         index_abduction, index_proximal, index_medium,
         middle_abduction, middle_proximal, middle_medium,
         ring_abduction, ring_proximal, ring_medium]
# Thumb base 0..90 deg, abductions -15..15 deg, flexions 0..90 deg (as
# config/mapping/sah_cyberglove.yaml), in rad.
min: [0.0, -0.2617993877991494, 0.0, 0.0,
      -0.2617993877991494, 0.0, 0.0,
      -0.2617993877991494, 0.0, 0.0,
      -0.2617993877991494, 0.0, 0.0]
max: [1.5707963267948966, 0.2617993877991494, 1.5707963267948966, 1.5707963267948966,
      0.2617993877991494, 1.5707963267948966, 1.5707963267948966,
      0.2617993877991494, 1.5707963267948966, 1.5707963267948966,
      0.2617993877991494, 1.5707963267948966, 1.5707963267948966]
safe_pose: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]   # an open hand, fingers centred
max_speed: [6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6]   # rad/s
hardware:
  backend: ros2_control
  ros2_control:
    controller: forward_position               # or joint_trajectory
    controller_name: hand_position_controller  # commands on /hand_position_controller/commands
    # joints: the profile's names, in its order (list the stack's names here when they differ)
    joint_states_topic: /hand/joint_states     # a hand beside an arm: its own broadcaster's topic
    command_rate_hz: 500
    stale_ms: 100
    start_timeout_s: 5
    domain: 0                                  # the lab's ROS_DOMAIN_ID
    refuse_other_publishers: true
