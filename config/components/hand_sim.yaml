# teleop-hand-sim configuration (--config): the SIMULATED hand. Built-in defaults shown.
max_speed_rad_s: 6.0       # joint speed limit, rad/s
state_period_ms: 10.0      # state frames when no command arrives, ms
heartbeat_period_ms: 100.0 # hand heartbeat period, ms
can:
  interface: udp
  host_port: 0             # the host end's port; this end listens on host_port + 1
