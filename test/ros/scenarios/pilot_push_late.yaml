# rostest monitor: a 2 N.m pilot push from t = 1.65 s on a yoke whose drive was never enabled, so the pilot holds
# (accelerates) the limp yoke and C_mes reads about Jm / (Jm + Jy) x 2 N.m: hw/enable must be refused then.
name: rostest_pilot_push_late
description: "rostest: 2 N.m pilot push from t = 1.65 s, no pilot impedance"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  torque:
    - shape: step
      t_start: 1.65    # [s]
      amplitude: 2.0   # [N.m]
