# rostest: a 2 N.m pilot push from t = 0.6 s held for the rest of the run, so the motor holds a non-zero torque
# (safety tests: the torque must then go to zero on a trip or a lost controller).
name: rostest_pilot_push
description: "rostest: 2 N.m pilot push from t = 0.6 s, no pilot impedance"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  torque:
    - shape: step
      t_start: 0.6     # [s]
      amplitude: 2.0   # [N.m]
