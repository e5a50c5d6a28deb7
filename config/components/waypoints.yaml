# teleop-waypoints configuration (--config): every key with its built-in default, unit,
# range and meaning. The command line's --fine-step, --coarse-step, --max-speed,
# --preview-s and --rate override them. The tool, its keys and the file it writes:
# docs/waypoints.md. Printed by teleop-waypoints --print-config.
fine_step: 0.01  # motor units; a number in [1e-04, 0.2]: one fine step of a key; at most coarse_step
coarse_step: 0.05  # motor units; a number in [1e-04, 0.2]: one coarse step of a key, and the most any motor's command changes from one published command to the next
max_speed: 0.5  # motor units/s; a number in [0.01, 2]: how fast the commanded motors move toward what the keys set (a recalled waypoint, the preview)
preview_s: 4  # s; a number in [0.5, 60]: one preview sweep of a gesture, p 0 -> 1 -> 0
rate_hz: 50  # Hz; a number in [20, 200]: commands published per second (the hand server's command timeout is 200 ms)
