# teleop-hand-sim configuration (--config): the SIMULATED hand. Built-in defaults shown.
range_tolerance_rad: 0.01  # setpoints this far beyond a joint range are clamped; further: refused
max_speed_rad_s: 6.0       # joint speed limit, rad/s
state_period_ms: 10.0      # state frames when no command arrives, ms
min_state_period_ms: 0.0   # at most one state per this, ms; 0: one per command (2 at 1 kHz)
heartbeat_period_ms: 100.0 # hand heartbeat period, ms
host_timeout_ms: 500.0     # no host heartbeat for this long: hold where it is
can:
  interface: auto
  device: vcan0
  host_port: 0             # the host end's port; this end listens on host_port + 1
