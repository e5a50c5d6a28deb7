# teleop-hand-sim configuration (--config): the SIMULATED hand. Built-in defaults shown.
# The hand it simulates is a profile (--hand sah|adapt|FILE; docs/hands.md): its joints,
# ranges, speed limits, lag and CAN scale. The keys in rad (commented out below) are for a
# profile in rad (the SAH); with a profile in motor units (the ADAPT) they are refused, so
# this file serves both hands as it is.
# range_tolerance_rad: 0.01  # setpoints this far beyond a joint range are clamped; further:
#                            # refused (0.01 of the profile's units for a motor profile)
# max_speed_rad_s: 6.0       # joint speed limit, rad/s, every joint (default: the profile's max_speed)
# time_constant_ms: 0        # first-order lag of every joint, ms (default: the profile's; adapt 50)
state_period_ms: 10.0      # state frames when no command arrives, ms
min_state_period_ms: 0.0   # at most one state per this, ms; 0: one per command (2 at 1 kHz)
heartbeat_period_ms: 100.0 # hand heartbeat period, ms
host_timeout_ms: 500.0     # no host heartbeat for this long: hold where it is
can:
  interface: auto
  device: vcan0
  host_port: 0             # the host end's port; this end listens on host_port + 1
