# teleop-arm-server --config: the SIMULATED Franka Research 3 (FR3), 7 DoF.
# Values shown are the built-in defaults (a test checks that this file equals them).
#
# Source: Franka Robotics, "Robot and interface specifications" for FR3 (the FCI
# documentation): the modified (Craig) Denavit-Hartenberg table, the flange 0.107 m beyond
# joint 7, and the joint position and velocity limits in the "Limits for Franka Research 3"
# table. The DH table is the same one Franka publishes for Panda; the limits are FR3's own.
# Frames: base = link 0 (z up along joint 1), pose = the flange (no hand, no TCP offset).

rate_hz: 1000.0                  # joint-state integration rate, Hz
idle_publish_hz: 100.0           # teleop/arm/state rate between commands, Hz
command_timeout_ms: 200.0        # no valid command for this long: STALE_COMMAND
stop_time_s: 0.2                 # on stale / release: decelerate to zero joint velocity within this, s
workspace_min_m: [0.0, -0.7, 0.05]   # targets outside this box (base frame) are refused
workspace_max_m: [0.85, 0.7, 1.1]

arm:
  name: fr3
  convention: modified           # modified (Craig) | standard
  dh:                            # one column per joint, 1..7
    a_m:              [1.7e308, 1.7e308, 0.0, 1.7e308, -0.0825, 0.0, 0.088]
    alpha_rad:        [0.0, -1.5707963267948966, 1.5707963267948966, 1.5707963267948966, -1.5707963267948966, 1.5707963267948966, 1.5707963267948966]
    d_m:              [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0]
    theta_offset_rad: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  flange_xyz_m: [0.0, 0.0, 0.107]  # last joint frame -> flange
  flange_rpy_rad: [0.0, 0.0, 0.0]
  limits:
    q_min_rad:    [-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159]
    q_max_rad:    [2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159]
    qd_max_rad_s: [2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26]
  # Franka's "ready" pose [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4]: flange at (0.307, 0, 0.590) m.
  home_rad:    [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]
  posture_rad: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]

ik:                              # damped-least-squares differential IK (docs/arm.md)
  position_gain: 20.0            # 1/s: commanded m/s per m of error
  orientation_gain: 20.0         # 1/s: commanded rad/s per rad of error
  max_linear_speed: 0.5          # m/s
  max_angular_speed: 2.0         # rad/s
  damping_max: 0.05              # damping lambda at manipulability 0
  manipulability_threshold: 0.01 # below this manipulability the damping grows (a singularity event)
  nullspace_gain: 1.0            # 1/s, pull toward posture_rad in the nullspace (7-DoF arms)
  limit_margin_rad: 0.02         # joints stop this far from their position limits
