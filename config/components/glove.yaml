# teleop-glove configuration (--config). Values shown are the built-in defaults.
source: synthetic        # synthetic: a scripted operator (free motion of every finger)
rate_hz: 100.0           # publishing rate, Hz (--rate overrides)
duration_s: 0.0          # stop after this long, s; 0: until SIGINT/SIGTERM (--duration overrides)
synthetic:
  seed: 42               # noise seed: the same seed gives the same samples
  period_s: 4.0          # one open-close cycle of the fingers, s
  noise_counts: 1.0      # sensor noise, standard deviation in raw counts
