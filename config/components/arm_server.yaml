# teleop-arm-server configuration (--config): the SIMULATED Cartesian arm. Built-in defaults.
rate_hz: 1000.0                # integration rate, Hz
idle_publish_hz: 100.0         # state rate when no new command arrives, Hz
max_linear_speed: 0.5          # m/s
max_angular_speed: 2.0         # rad/s
command_timeout_ms: 200.0      # no command for this long: status STALE_COMMAND (stops, holds)
initial_position_m: [0.5, 0.0, 0.4]
