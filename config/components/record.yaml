# teleop-record configuration (--config). Values shown are the built-in defaults.
topics: [all]            # all, or names: teleop/glove or glove, wrist, hand_command, arm_command, hand_state, arm_state
duration_s: 0.0          # stop after this long, s; 0: until SIGINT/SIGTERM (--duration overrides)
flush_interval_s: 1.0    # rows reach the disk (write + fdatasync) at least this often, s
format: csv              # csv: a session folder of CSV files; mcap: one MCAP file for Foxglove (docs/foxglove.md; --format overrides)
