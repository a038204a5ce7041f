# rostest (coupling, copilot side): hands off until t = 3.0 s, then -3 N.m for 0.6 s (against the pilot).
name: rostest_copilot_oppose
description: "rostest: copilot pushes -3 N.m between 3.0 and 3.6 s"
controller: config/controllers/pd.yaml
duration: 4.0     # [s]
pilot:
  torque:
    - shape: step
      t_start: 3.0     # [s]
      duration: 0.6    # [s]
      amplitude: -3.0  # [N.m]
