# teleop-waypoints configuration (--config). Values shown are the built-in defaults; the
# command line's --fine-step, --coarse-step, --max-speed, --preview-s and --rate override
# them. The tool, its keys and the file it writes: docs/waypoints.md.
fine_step: 0.01     # motor units per fine step (0.0001..0.2, at most coarse_step)
coarse_step: 0.05   # motor units per coarse step (0.0001..0.2); also the most any motor's
                    # command changes from one published command to the next
max_speed: 0.5      # motor units/s (0.01..2): how fast the commanded motors move toward what
                    # the keys set (a recalled waypoint, the preview)
preview_s: 4.0      # s (0.5..60): one preview sweep of a gesture, p 0 -> 1 -> 0
rate_hz: 50.0       # commands per second (20..200); the hand server's command timeout is 200 ms
