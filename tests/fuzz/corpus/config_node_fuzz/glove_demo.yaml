# teleop-glove for deploy/demo.sh: the synthetic operator's whole script (free motion and
# all nine grasps) in 12 s, so that a bounded demo shows every grasp in its confusion table.
source: synthetic
rate_hz: 100.0
synthetic:
  seed: 42
  free_motion_s: 3.0
  grasp_s: 1.0
gesture_operator:        # deploy/demo.sh --mapping gesture|direct: the three gestures in 9 s
  close_s: 1.5
  hold_s: 0.5
  open_s: 0.8
  rest_s: 0.2
