# teleop-glove configuration (--config). Values shown are the built-in defaults.
source: synthetic        # synthetic: a scripted operator (free motion, then paper 1's nine grasps)
rate_hz: 100.0           # publishing rate, Hz (--rate overrides)
duration_s: 0.0          # stop after this long, s; 0: until SIGINT/SIGTERM (--duration overrides)
synthetic:
  seed: 42               # noise and variation seed: the same seed gives the same samples
  period_s: 4.0          # one open-close cycle of the free motion, s
  noise_counts: 1.0      # sensor noise, standard deviation in raw counts
  hand_size: 1.0         # the operator's hand size relative to the nominal one, 0.85..1.15
  free_motion_s: 8.0     # free motion at the start of every cycle, s
  grasp_s: 4.0           # one grasp (shape, close, hold, open, relax), s; nine per cycle
  grasps: true           # false: free motion only
