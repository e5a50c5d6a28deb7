# teleop-glove configuration (--config). Values shown are the built-in defaults.
source: synthetic        # synthetic: a scripted operator; replay: a recorded session (replay.path)
rate_hz: 100.0           # publishing rate, Hz (--rate overrides)
duration_s: 0.0          # stop after this long, s; 0: until SIGINT/SIGTERM (--duration overrides)
synthetic:
  script: tasks          # tasks: free motion, then paper 1's nine grasps; calibration: the
                         # teleop-calibrate protocol played by a simulated user (docs/calibration.md)
  calibration_seed: 7    # script calibration: draws the simulated user's sensor ranges
  seed: 42               # noise and variation seed: the same seed gives the same samples
  period_s: 4.0          # one open-close cycle of the free motion, s
  noise_counts: 1.0      # sensor noise, standard deviation in raw counts
  hand_size: 1.0         # the operator's hand size relative to the nominal one, 0.85..1.15
  free_motion_s: 8.0     # free motion at the start of every cycle, s
  grasp_s: 4.0           # one grasp (shape, close, hold, open, relax), s; nine per cycle
  grasps: true           # false: free motion only
replay:
  path: ""               # source replay: a session folder or its glove.csv (docs/session.md)
  speed: 1.0             # 2: twice as fast, 0.5: half speed
operator: cyberglove     # cyberglove: paper 1's operator, 22 raw counts (GLOVE_CYBERGLOVE_RAW22);
                         # gesture: paper 2's SIMULATED operator, 20 joint angles in rad
                         # (GLOVE_JOINT_ANGLES20), power, semi-power, precision in turn (--operator)
gesture_operator:        # the gesture operator (operator: gesture)
  seed: 42               # noise, style and per-repetition variation seed
  hand_length_cm: 18.3   # hand length, cm (the paper's expert; Tables I/II list the testers)
  hand_width_cm: 10.5    # hand width, cm
  noise_rad: 0.01        # sensor noise, standard deviation, rad
  style_rad: 0.05        # the operator's own fixed offset of each closed pose, rad
  close_s: 2.0           # closing a gesture from open, s
  hold_s: 1.0            # holding it closed, s
  open_s: 1.0            # opening again, s
  rest_s: 0.5            # resting open before the next gesture, s
