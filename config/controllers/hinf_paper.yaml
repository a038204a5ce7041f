# Second-order structured H-infinity controller K(s) of sec. 4, as printed in the paper, eq. (5).
# Inputs (in this order): theta_ref - theta_y [rad], theta_m [rad], C_mes [N.m]; output C_m [N.m].
# Continuous time: discretized by Tustin at the loop period, as the paper does (sec. 3).
# The numbers are copied exactly as printed (4 significant digits); they are not re-tuned here.
type: state_space
name: hinf_paper
description: "Structured H-infinity controller, eq. (5) of the paper, as printed"
state_space:
  domain: continuous
  # as printed in the paper, eq. (5):
  A: [[-14.85, 388.1],
      [-1.099, -120.8]]            # [1/s]
  B: [[-1854, -29.4, 20.79],
      [471, 12.31, 2.032]]         # columns: per rad, per rad, per N.m
  C: [[-0.03916, 3.374]]           # [N.m per state unit]
  D: [[0.3516, -0.3053, -0.02547]] # [N.m/rad, N.m/rad, N.m/N.m]
  input_scale: [1.0, 1.0, 1.0]     # no rescaling of (theta_ref - theta_y, theta_m, C_mes) [-]
  output_scale: 1.0                # [-]
  prewarp_rad_s: 0.0               # plain Tustin, as in the paper [rad/s]
