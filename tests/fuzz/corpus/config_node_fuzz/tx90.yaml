# teleop-arm-server --config: the SIMULATED Staeubli TX90, 6 DoF (paper 1's arm).
#
# Source and uncertainty: the geometry is the standard-DH model of the TX90 as commonly
# published from Staeubli's TX90 instruction manual and data sheet: shoulder height 478 mm,
# shoulder offset 50 mm, upper arm 425 mm, elbow lateral offset 50 mm, forearm 425 mm,
# wrist-to-flange 100 mm (reach about 1000 mm). Joint ranges (deg) J1 +-180, J2 +-130,
# J3 +-145, J4 +-270, J5 -115..+140, J6 +-270 and nominal speeds (deg/s) 400, 400, 430, 540,
# 475, 760 are the data sheet's as widely reproduced. This project could not check them
# against the manual itself: treat lengths as good to a few mm and limits as nominal; the
# variants (TX90, TX90L, TX90XL) differ. Zero (Staeubli's) is the arm upright: the
# theta offsets -90 deg (J2) and +90 deg (J3) put the DH frames there.
# Frames: base = link 0 (z up along joint 1), pose = the flange.

rate_hz: 1000.0
idle_publish_hz: 100.0
command_timeout_ms: 200.0
stop_time_s: 0.2
workspace_min_m: [0.0, -0.9, 0.0]
workspace_max_m: [1.0, 0.9, 1.4]

arm:
  name: tx90
  convention: standard
  dh:
    a_m:              [0.05, 0.425, 0.0, 0.0, 0.0, 0.0]
    alpha_rad:        [-1.5707963267948966, 0.0, 1.5707963267948966, -1.5707963267948966, 1.5707963267948966, 0.0]
    d_m:              [0.478, 0.0, 0.05, 0.425, 0.0, 0.1]
    theta_offset_rad: [0.0, -1.5707963267948966, 1.5707963267948966, 0.0, 0.0, 0.0]
  flange_xyz_m: [0.0, 0.0, 0.0]
  flange_rpy_rad: [0.0, 0.0, 0.0]
  limits:                        # the degrees above, in rad
    q_min_rad:    [-3.141592653589793, -2.2689280275926285, -2.530727415391778, -4.71238898038469, -2.007128639793479, -4.71238898038469]
    q_max_rad:    [3.141592653589793, 2.2689280275926285, 2.530727415391778, 4.71238898038469, 2.443460952792061, 4.71238898038469]
    qd_max_rad_s: [6.981317007977318, 6.981317007977318, 7.504915783575617, 9.42477796076938, 8.290313946973065, 13.264502315156905]
  # Forearm level, flange pointing down: flange at (0.475, 0.05, 0.803) m.
  home_rad:    [0.0, 0.0, 1.5707963267948966, 0.0, 1.5707963267948966, 0.0]
  posture_rad: [0.0, 0.0, 1.5707963267948966, 0.0, 1.5707963267948966, 0.0]

ik:
  position_gain: 20.0
  orientation_gain: 20.0
  max_linear_speed: 0.5
  max_angular_speed: 2.0
  damping_max: 0.05
  manipulability_threshold: 0.01
  nullspace_gain: 1.0            # unused: the TX90 has no redundancy
  limit_margin_rad: 0.02
