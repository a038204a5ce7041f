# Written by yoke_feel_test --write-scenario: the feel test's rig (a spring 8 N.m/rad and damper 1 N.m.s/rad
# to the commanded path) as the pilot model, every test one after the other from 2 s (docs/force_feel.md).
name: feel_test_transport_pitch
description: "feel test rig: release_positive@2"
controller: config/controllers/pd.yaml
duration: 9
pilot:
  impedance: {Jp: 0.0, Dp: 1, Kp: 8}
  events:
    - {type: clench, t: 6, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
  torque:
    - {shape: ramp_hold, t_start: 2.5, ramp_time: 1.5, amplitude: 5.02285714255}
    - {shape: step, t_start: 2.5, duration: 1.5, amplitude: 0.418571428546}
    - {shape: step, t_start: 6, amplitude: -5.02285714255}
