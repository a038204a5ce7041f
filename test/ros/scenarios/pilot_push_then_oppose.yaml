# rostest (coupling, pilot side): 1 N.m push from t = 0.5 s; from t = 3.0 s to 3.6 s the push is 3 N.m, against
# the copilot's -3 N.m of copilot_oppose.yaml (dual input: both beyond the 2 N.m threshold, opposite signs).
name: rostest_pilot_push_then_oppose
description: "rostest: pilot pushes 1 N.m from 0.5 s, 3 N.m between 3.0 and 3.6 s"
controller: config/controllers/pd.yaml
duration: 4.0     # [s]
pilot:
  torque:
    - shape: step
      t_start: 0.5     # [s]
      amplitude: 1.0   # [N.m]
    - shape: step
      t_start: 3.0     # [s]
      duration: 0.6    # [s]
      amplitude: 2.0   # [N.m], on top of the 1 N.m push
