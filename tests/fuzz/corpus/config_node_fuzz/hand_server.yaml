# teleop-hand-server configuration (--config). Values shown are the built-in defaults.
# State machine and protocol: docs/can-protocol.md.
# Setpoints are saturated into [y_min_rad, y_max_rad] per joint (SAH order, rad).
y_min_rad: [0.0, -0.261799, 0.0, 0.0, -0.261799, 0.0, 0.0, -0.261799, 0.0, 0.0, -0.261799, 0.0, 0.0]
y_max_rad: [1.570796, 0.261799, 1.570796, 1.570796, 0.261799, 1.570796, 1.570796, 0.261799, 1.570796, 1.570796, 0.261799, 1.570796, 1.570796]
command_timeout_ms: 200.0         # no command for this long: STALE_COMMAND (the hand holds)
safe_pose_after_ms: 1000.0        # stale this long more: SAFE_POSE (ramp to safe_pose_rad)
safe_pose_rad: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]  # an open hand, fingers centred
safe_pose_speed_rad_s: 0.5        # ramp speed to the safe pose, rad/s
hand_heartbeat_timeout_ms: 500.0  # no hand heartbeat for this long: FAULT
heartbeat_period_ms: 100.0        # host heartbeat period on the bus
state_period_ms: 50.0             # publish a state at least this often, even if the hand is silent
bus_off_recovery: auto            # auto: retry bus_off_retry_ms after a bus-off; manual: never
bus_off_retry_ms: 1000.0
can:
  interface: auto        # auto: socketcan if `device` exists, else udp (CAN simulated over UDP)
  device: vcan0          # SocketCAN interface; name can0 here to drive a real hand
  host_port: 0           # udp: this end's port; 0: 6000 + 2 * domain. The hand listens on +1.
