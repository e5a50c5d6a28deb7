# Paper 1's mapping: CyberGlove (22 channels) -> Schunk SAH hand (13 commanded joints).
# Used by teleop-mapper and teleop-map (--config). Every key is optional: a missing key keeps
# the built-in default, and the values below ARE the built-in defaults (a test checks it).
# Unknown keys are rejected. Units: raw glove counts, rad, deg where the key says so.
# How each equation of the paper is read: docs/mapping.md.

glove:
  channels: 22            # CyberGlove: Fig. 3 ids a..u are channels 0..20, 21 is the wrist
  layout:                 # glove channel of each sensor the mapping reads (Fig. 3 id)
    thumb_base: 2               # S_B^T (c), thumb roll
    thumb_index_abduction: 3    # S_A^TI (d)
    thumb_medium: 4             # S_M^T (e)
    thumb_distal: 5             # S_D^T (f)
    index_proximal: 6           # S_P^I (g)
    index_medium: 7             # S_M^I (h)
    index_distal: 8             # S_D^I (i)
    index_middle_abduction: 9   # S_A^IM (j)
    middle_proximal: 10         # S_P^M (k)
    middle_medium: 11           # S_M^M (l)
    middle_distal: 12           # S_D^M (m)
    middle_ring_abduction: 13   # S_A^MR (n)
    ring_proximal: 14           # S_P^R (o)
    ring_medium: 15             # S_M^R (p)
    ring_distal: 16             # S_D^R (q)

calibration:              # per channel [x_min, x_max] in raw counts; 0..255 until calibrated
  x_min: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  x_max: [255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255, 255]

sah:
  # [y_min, y_max] per SAH joint in rad (Fig. 1 order): the range the mapping scales into.
  # NOMINAL values (flexion 0..90 deg, abduction -15..15 deg, thumb roll 0..90 deg), not
  # measured on a hand: replace them with the range measured on yours (paper 1, Sec. III-A).
  y_min_rad:
    -        0.0   #  0 J_B^T thumb base (roll)
    -  -0.261799   #  1 J_A^T thumb abduction
    -        0.0   #  2 J_P^T thumb proximal
    -        0.0   #  3 J_M^T thumb medium
    -  -0.261799   #  4 J_A^I index abduction
    -        0.0   #  5 J_P^I index proximal
    -        0.0   #  6 J_M^I index medium
    -  -0.261799   #  7 J_A^M middle abduction
    -        0.0   #  8 J_P^M middle proximal
    -        0.0   #  9 J_M^M middle medium
    -  -0.261799   # 10 J_A^R ring abduction
    -        0.0   # 11 J_P^R ring proximal
    -        0.0   # 12 J_M^R ring medium
  y_max_rad:
    -   1.570796   #  0 J_B^T thumb base (roll)
    -   0.261799   #  1 J_A^T thumb abduction
    -   1.570796   #  2 J_P^T thumb proximal
    -   1.570796   #  3 J_M^T thumb medium
    -   0.261799   #  4 J_A^I index abduction
    -   1.570796   #  5 J_P^I index proximal
    -   1.570796   #  6 J_M^I index medium
    -   0.261799   #  7 J_A^M middle abduction
    -   1.570796   #  8 J_P^M middle proximal
    -   1.570796   #  9 J_M^M middle medium
    -   0.261799   # 10 J_A^R ring abduction
    -   1.570796   # 11 J_P^R ring proximal
    -   1.570796   # 12 J_M^R ring medium

joint_space:
  mu_deg: 6.0             # Algorithm 2's least finger separation, deg (applied in the middle
                          # abduction joint's normalised units: mu / (y_max - y_min))

wrist:                    # wrist pose -> arm target (absolute offset mapping)
  tracker_origin_m: [0.0, 0.0, 0.0]    # tracker frame point that maps to arm_origin_m
  arm_origin_m: [0.5, 0.0, 0.4]        # arm base frame, m
  translation_scale: 1.0               # arm m per wrist m
  workspace_min_m: [0.2, -0.5, 0.1]    # targets are saturated into this box (arm base frame)
  workspace_max_m: [0.8, 0.5, 0.8]
