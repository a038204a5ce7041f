# rostest feel_inputs: a free yoke (arm damping only) that the pilot pushes nose-down with 4.5 N.m from 5.5 s to
# 6.5 s, while the test's autopilot holds it at +0.1 rad: above transport_pitch's override_force (3 N.m) for
# longer than its override_time (0.4 s), so the back-drive is overridden.
name: rostest_feel_override_push
description: "rostest: arm damping 1 N.m.s/rad, -4.5 N.m pilot push from 5.5 s to 6.5 s"
controller: config/controllers/pd.yaml
duration: 60.0    # [s]
pilot:
  impedance:
    Dp: 1.0          # [N.m.s/rad]
  torque:
    - shape: step
      t_start: 5.5     # [s]
      duration: 1.0    # [s]
      amplitude: -4.5  # [N.m]
