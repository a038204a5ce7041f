# Sec. 3.2 of the paper: yoke free (no pilot); a step is added to the torque measurement at the
# admittance input and theta_y follows Yref = 1 / (Ja s^2 + Da s + Ka): final value 1 N.m / Ka = 1 rad.
# Keys and units: see include/active_yoke/core/config.h (ScenarioConfig); controller paths are resolved
# relative to this file's directory, then to the package root.
name: free_step
description: "Sec. 3.2 step test: free yoke, 1 N.m step at the admittance input at t = 0.5 s, PD inner loop"
controller: ../controllers/pd.yaml
admittance:
  Ja: 1.0       # [kg.m^2]
  Da: 0.44      # [N.m.s/rad]
  Ka: 1.0       # [N.m/rad]
  mode: normal
# Yref has wn = 1 rad/s and zeta = 0.22: the envelope exp(-0.22 t) falls below 0.2 % after about 28 s.
duration: 30.0  # [s]
external_torque:
  - shape: step
    t_start: 0.5     # [s]
    amplitude: 1.0   # [N.m]
sensors:
  seed: 1
expected_final_theta_y: 1.0  # 1 N.m / Ka [rad]
