# rostest: the copilot pushes -3 N.m from t = 0.6 s to the end, against the pilot's +3 N.m (pilot_hold_push.yaml).
name: rostest_copilot_hold_oppose
description: "rostest: -3 N.m copilot torque from t = 0.6 s, held"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  torque:
    - shape: step
      t_start: 0.6     # [s]
      amplitude: -3.0  # [N.m]
