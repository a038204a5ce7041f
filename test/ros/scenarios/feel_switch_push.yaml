# rostest feel_switch: a steady 1 N.m pilot push from 0.6 s (arm damping 1 N.m.s/rad), so the yoke sits
# deflected on the feel's gradient while the profile is switched under it.
name: rostest_feel_switch_push
description: "rostest: 1 N.m pilot push from 0.6 s, arm damping 1 N.m.s/rad"
controller: config/controllers/pd.yaml
duration: 60.0    # [s]
pilot:
  impedance:
    Dp: 1.0          # [N.m.s/rad]
  torque:
    - shape: step
      t_start: 0.6     # [s]
      duration: 60.0   # [s]
      amplitude: 1.0   # [N.m]
