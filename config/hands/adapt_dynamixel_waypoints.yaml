# The waypoints of the ADAPT-style servo hand (config/hands/adapt_dynamixel.yaml) for paper
# 2's gesture mapping, recorded with teleop-waypoints on the SIMULATED chain of that profile
# (teleop-dynamixel-sim --hand config/hands/adapt_dynamixel.yaml, behind teleop-hand-server's
# dynamixel backend), starting from the paper's ADAPT waypoints: each loaded onto the servos
# (l) and captured (c). They are therefore the paper's values, recorded through this hand's
# backend: the starting set a lab edits on its own hand (docs/dynamixel.md, "Recording
# waypoints on the hand"), not a pose anyone has checked on a built hand. The test
# integration_dynamixel_waypoints records them again on the chain and compares.
# Waypoints of hand 'adapt_dynamixel' for paper 2's gesture mapping, written by teleop-waypoints (docs/waypoints.md).
# Per gesture, the 12 motor commands at p = 0, 0.2, ..., 1. A mapping config uses them
# with  gesture: {waypoints_file: THIS_FILE}  (relative to the mapping config's folder)
gesture:
  waypoints:
    power:
      - [0.1, 0.125, 0.143, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.5]   # p = 0
      - [0.328, 0.216, 0.228, 0.31, 0.223, 0.31, 0.223, 0.3, 0.219, 0.289, 0.215, 0.557]   # p = 0.2
      - [0.446, 0.333, 0.363, 0.483, 0.374, 0.483, 0.374, 0.465, 0.363, 0.446, 0.352, 0.614]   # p = 0.4
      - [0.542, 0.464, 0.529, 0.639, 0.552, 0.639, 0.552, 0.614, 0.533, 0.588, 0.515, 0.671]   # p = 0.6
      - [0.625, 0.603, 0.719, 0.785, 0.75, 0.785, 0.75, 0.753, 0.723, 0.72, 0.696, 0.729]   # p = 0.8
      - [0.7, 0.75, 0.929, 0.923, 0.964, 0.923, 0.964, 0.885, 0.928, 0.846, 0.891, 0.786]   # p = 1
    semi-power:
      - [0.1, 0.125, 0.143, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.5]   # p = 0
      - [0.367, 0.179, 0.167, 0.289, 0.138, 0.289, 0.138, 0.279, 0.138, 0.268, 0.138, 0.429]   # p = 0.2
      - [0.504, 0.25, 0.204, 0.446, 0.157, 0.446, 0.157, 0.428, 0.157, 0.41, 0.157, 0.357]   # p = 0.4
      - [0.615, 0.328, 0.25, 0.588, 0.18, 0.588, 0.18, 0.563, 0.18, 0.537, 0.18, 0.286]   # p = 0.6
      - [0.712, 0.412, 0.301, 0.72, 0.206, 0.72, 0.206, 0.688, 0.206, 0.656, 0.206, 0.214]   # p = 0.8
      - [0.8, 0.5, 0.357, 0.846, 0.235, 0.846, 0.235, 0.808, 0.235, 0.769, 0.235, 0.143]   # p = 1
    precision:
      - [0.1, 0.125, 0.143, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.5]   # p = 0
      - [0.405, 0.234, 0.212, 0.226, 0.18, 0.226, 0.18, 0.109, 0.138, 0.098, 0.138, 0.471]   # p = 0.2
      - [0.562, 0.375, 0.324, 0.336, 0.264, 0.336, 0.264, 0.132, 0.157, 0.114, 0.157, 0.443]   # p = 0.4
      - [0.689, 0.531, 0.459, 0.435, 0.364, 0.435, 0.364, 0.154, 0.18, 0.128, 0.18, 0.414]   # p = 0.6
      - [0.8, 0.699, 0.615, 0.527, 0.474, 0.527, 0.474, 0.173, 0.206, 0.141, 0.206, 0.386]   # p = 0.8
      - [0.9, 0.875, 0.786, 0.615, 0.593, 0.615, 0.593, 0.192, 0.235, 0.154, 0.235, 0.357]   # p = 1
