# Paper 2's mapping: a Manus-like glove (20 joint angles, rad) -> the ADAPT hand (12 motor
# commands, each 0..1, 0 open). Used by teleop-mapper, teleop-map, teleop-train and teleop-eval
# with --mapping gesture|direct (--config). Every key is optional: a missing key keeps the
# built-in default, and the values below ARE the built-in defaults (a test checks it).
# Unknown keys are rejected. The other sections of a mapping file (wrist, ...; see
# sah_cyberglove.yaml) may be added here too. How the paper is read: docs/mapping.md.
#
# Glove angles, 4 per finger (index 4 f + k; f: 0 thumb, 1 index, 2 middle, 3 ring, 4 little):
#   thumb k: 0 CMC abduction, 1 CMC flexion, 2 MCP flexion, 3 IP flexion
#   finger k: 0 MCP abduction (spread), 1 MCP flexion, 2 PIP flexion, 3 DIP flexion
# ADAPT motors: 0 thumb opposition, 1 thumb flexion, 2 thumb distal, 3/4 index MCP / PIP-DIP,
#   5/6 middle, 7/8 ring, 9/10 little, 11 finger spread.

gesture:
  # Classifier (SVM) and the three progress regressions, one file; relative paths are taken
  # from this file's folder. Made by: teleop-train --seed 42 --out-dir config/models
  model: ../models/gesture_manus.model
  # Per gesture, the motor commands recorded at p = 0, 0.2, 0.4, 0.6, 0.8, 1 (the paper's
  # "signal mixer" step). Another robot hand: replace these 18 rows; no retraining. Or name a
  # waypoint file instead of the rows (not both), relative to this file's folder, as
  # teleop-waypoints writes it (docs/waypoints.md):  waypoints_file: my_hand_waypoints.yaml
  # These are the SIMULATED mixer's commands for the synthetic expert's nominal gestures.
  waypoints:
    power:
      - [0.100, 0.125, 0.143, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.500]   # p = 0.0
      - [0.328, 0.216, 0.228, 0.310, 0.223, 0.310, 0.223, 0.300, 0.219, 0.289, 0.215, 0.557]   # p = 0.2
      - [0.446, 0.333, 0.363, 0.483, 0.374, 0.483, 0.374, 0.465, 0.363, 0.446, 0.352, 0.614]   # p = 0.4
      - [0.542, 0.464, 0.529, 0.639, 0.552, 0.639, 0.552, 0.614, 0.533, 0.588, 0.515, 0.671]   # p = 0.6
      - [0.625, 0.603, 0.719, 0.785, 0.750, 0.785, 0.750, 0.753, 0.723, 0.720, 0.696, 0.729]   # p = 0.8
      - [0.700, 0.750, 0.929, 0.923, 0.964, 0.923, 0.964, 0.885, 0.928, 0.846, 0.891, 0.786]   # p = 1.0
    semi-power:
      - [0.100, 0.125, 0.143, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.500]   # p = 0.0
      - [0.367, 0.179, 0.167, 0.289, 0.138, 0.289, 0.138, 0.279, 0.138, 0.268, 0.138, 0.429]   # p = 0.2
      - [0.504, 0.250, 0.204, 0.446, 0.157, 0.446, 0.157, 0.428, 0.157, 0.410, 0.157, 0.357]   # p = 0.4
      - [0.615, 0.328, 0.250, 0.588, 0.180, 0.588, 0.180, 0.563, 0.180, 0.537, 0.180, 0.286]   # p = 0.6
      - [0.712, 0.412, 0.301, 0.720, 0.206, 0.720, 0.206, 0.688, 0.206, 0.656, 0.206, 0.214]   # p = 0.8
      - [0.800, 0.500, 0.357, 0.846, 0.235, 0.846, 0.235, 0.808, 0.235, 0.769, 0.235, 0.143]   # p = 1.0
    precision:
      - [0.100, 0.125, 0.143, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.077, 0.126, 0.500]   # p = 0.0
      - [0.405, 0.234, 0.212, 0.226, 0.180, 0.226, 0.180, 0.109, 0.138, 0.098, 0.138, 0.471]   # p = 0.2
      - [0.562, 0.375, 0.324, 0.336, 0.264, 0.336, 0.264, 0.132, 0.157, 0.114, 0.157, 0.443]   # p = 0.4
      - [0.689, 0.531, 0.459, 0.435, 0.364, 0.435, 0.364, 0.154, 0.180, 0.128, 0.180, 0.414]   # p = 0.6
      - [0.800, 0.699, 0.615, 0.527, 0.474, 0.527, 0.474, 0.173, 0.206, 0.141, 0.206, 0.386]   # p = 0.8
      - [0.900, 0.875, 0.786, 0.615, 0.593, 0.615, 0.593, 0.192, 0.235, 0.154, 0.235, 0.357]   # p = 1.0

direct:
  # The six finger-group networks (MLP 32-64-32), one file, made by teleop-train.
  model: ../models/direct_manus.model
  # Which glove angles each network reads and which motors it commands (every motor exactly
  # once). Changing them needs retraining: a model trained for other groups is refused.
  groups:
    thumb:  {inputs: [0, 1, 2, 3],    outputs: [0, 1, 2]}
    index:  {inputs: [5, 6, 7],       outputs: [3, 4]}
    middle: {inputs: [9, 10, 11],     outputs: [5, 6]}
    ring:   {inputs: [13, 14, 15],    outputs: [7, 8]}
    little: {inputs: [17, 18, 19],    outputs: [9, 10]}
    spread: {inputs: [4, 8, 12, 16],  outputs: [11]}
