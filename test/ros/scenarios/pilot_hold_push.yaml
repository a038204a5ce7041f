# rostest: the pilot pushes +3 N.m from t = 0.6 s to the end (no pilot impedance), against a copilot pushing -3 N.m
# (copilot_hold_oppose.yaml): in spring mode the yokes then stand apart by 6 N.m / (Ka + 2 Kc).
name: rostest_pilot_hold_push
description: "rostest: +3 N.m pilot torque from t = 0.6 s, held"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  torque:
    - shape: step
      t_start: 0.6     # [s]
      amplitude: 3.0   # [N.m]
