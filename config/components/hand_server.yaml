# teleop-hand-server configuration (--config). Values shown are the built-in defaults.
# Setpoints are saturated into [y_min_rad, y_max_rad] per joint (SAH order, rad).
y_min_rad: [0.0, -0.261799, 0.0, 0.0, -0.261799, 0.0, 0.0, -0.261799, 0.0, 0.0, -0.261799, 0.0, 0.0]
y_max_rad: [1.570796, 0.261799, 1.570796, 1.570796, 0.261799, 1.570796, 1.570796, 0.261799, 1.570796, 1.570796, 0.261799, 1.570796, 1.570796]
command_timeout_ms: 200.0         # no command for this long: status STALE_COMMAND (hand holds)
hand_heartbeat_timeout_ms: 500.0  # no hand heartbeat for this long: status FAULT
heartbeat_period_ms: 100.0        # host heartbeat period on the bus
can:
  interface: udp         # udp: simulated CAN over UDP on 127.0.0.1 (no AF_CAN needed)
  host_port: 0           # this end's UDP port; 0: 47000 + 2 * domain. The hand listens on +1.
