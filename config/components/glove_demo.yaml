# teleop-glove for deploy/demo.sh: the synthetic operator's whole script (free motion and
# all nine grasps) in 12 s, so that a bounded demo shows every grasp in its confusion table.
source: synthetic
rate_hz: 100.0
synthetic:
  seed: 42
  free_motion_s: 3.0
  grasp_s: 1.0
