# PD position servo of sec. 3.1, eq. (2): C_m = Kp (theta_ref - theta_y) - Kv s / (tau_v s + 1) theta_m.
# Gains from the paper ("a good trade-off performance/stability is achieved for Kp = 150, Kv = 4.8").
type: pd
name: pd
description: "PD inner loop of sec. 3.1 (Kp = 150 N.m/rad, Kv = 4.8 N.m.s/rad)"
pd:
  Kp: 150.0     # proportional gain on the tracking error [N.m/rad]
  Kv: 4.8       # derivative gain on the motor rate at the gear output [N.m.s/rad]
  tau_v: 0.001  # time constant of the rate filter, one sample [s]
