# rostest (issue 19): the pilot's hand pushes the yoke with 2 N.m from t = 0.05 s (no impedance of its own), as
# the identification starts: against the identify node's hold the torque sensor reads it within the rest.
name: rostest_identify_hand_push
description: "rostest: 2 N.m pilot push from t = 0.05 s, held"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  torque:
    - shape: step
      t_start: 0.05    # [s]
      amplitude: 2.0   # [N.m]
