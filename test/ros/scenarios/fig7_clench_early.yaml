# rostest: the Fig. 7 story of config/scenarios/fig7_clench_pd.yaml compressed in time (PD inner loop, run with
# Ja = 0.1): relaxed grip, 1 N.m push ramped in from 0.6 s, clench (Kp 5 -> 100 N.m/rad, Jp 0.01 -> 0.05 kg.m^2)
# at t = 2.0 s. The paper: the loop goes unstable when the pilot clenches and the safety switch trips.
name: rostest_fig7_clench_early
description: "rostest: Fig. 7 with the clench at 2.0 s"
controller: config/controllers/pd.yaml
duration: 6.0     # [s]
pilot:
  impedance:
    Jp: 0.01    # [kg.m^2]
    Dp: 5.5     # [N.m.s/rad]
    Kp: 5.0     # [N.m/rad]
  events:
    - type: clench
      t: 2.0         # [s]
      rise_time: 0.2 # [s]
      Jp: 0.05       # [kg.m^2]
      Dp: 5.5        # [N.m.s/rad]
      Kp: 100.0      # [N.m/rad]
  torque:
    - shape: ramp_hold
      t_start: 0.6       # [s]
      ramp_time: 0.5     # [s]
      amplitude: 1.0     # [N.m]
