# Written by yoke_feel_test --write-scenario: the feel test's rig (a spring 8 N.m/rad and damper 1 N.m.s/rad
# to the commanded path) as the pilot model, every test one after the other from 2 s (docs/force_feel.md).
name: feel_test_light_aircraft_pitch
description: "feel test rig: static@2 moderate@31.0148587007 rapid@38.0148587007 release_positive@43.0148587007 release_negative@56.5148587007 trim_up@70.0148587007 trim_down@77.0148587007"
controller: config/controllers/pd.yaml
duration: 84.0148587007
pilot:
  impedance: {Jp: 0.0, Dp: 1, Kp: 8}
  events:
    - {type: clench, t: 48.5148587007, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
    - {type: clench, t: 56.5148587007, rise_time: 0.0, Jp: 0.0, Dp: 1, Kp: 8}
    - {type: clench, t: 62.0148587007, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
  torque:
    - {shape: ramp_hold, t_start: 4, ramp_time: 6.50371467518, amplitude: 6.75}
    - {shape: step, t_start: 4, duration: 6.50371467518, amplitude: 0.129733551077}
    - {shape: ramp_hold, t_start: 10.5037146752, ramp_time: 13.0074293504, amplitude: -12.85}
    - {shape: step, t_start: 10.5037146752, duration: 13.0074293504, amplitude: -0.12348712084}
    - {shape: ramp_hold, t_start: 23.5111440255, ramp_time: 6.50371467518, amplitude: 6.1}
    - {shape: step, t_start: 23.5111440255, duration: 6.50371467518, amplitude: 0.117240690603}
    - {shape: ramp_hold, t_start: 33.0148587007, ramp_time: 1, amplitude: 6.75}
    - {shape: step, t_start: 33.0148587007, duration: 1, amplitude: 0.84375}
    - {shape: ramp_hold, t_start: 34.0148587007, ramp_time: 2, amplitude: -12.85}
    - {shape: step, t_start: 34.0148587007, duration: 2, amplitude: -0.803125}
    - {shape: ramp_hold, t_start: 36.0148587007, ramp_time: 1, amplitude: 6.1}
    - {shape: step, t_start: 36.0148587007, duration: 1, amplitude: 0.7625}
    - {shape: ramp_hold, t_start: 40.0148587007, ramp_time: 0.5, amplitude: 6.75}
    - {shape: step, t_start: 40.0148587007, duration: 0.5, amplitude: 1.6875}
    - {shape: ramp_hold, t_start: 40.5148587007, ramp_time: 1, amplitude: -12.85}
    - {shape: step, t_start: 40.5148587007, duration: 1, amplitude: -1.60625}
    - {shape: ramp_hold, t_start: 41.5148587007, ramp_time: 0.5, amplitude: 6.1}
    - {shape: step, t_start: 41.5148587007, duration: 0.5, amplitude: 1.525}
    - {shape: ramp_hold, t_start: 45.0148587007, ramp_time: 1.5, amplitude: 2.67}
    - {shape: step, t_start: 45.0148587007, duration: 1.5, amplitude: 0.2225}
    - {shape: step, t_start: 48.5148587007, amplitude: -2.67}
    - {shape: ramp_hold, t_start: 58.5148587007, ramp_time: 1.5, amplitude: -2.5}
    - {shape: step, t_start: 58.5148587007, duration: 1.5, amplitude: -0.208333333333}
    - {shape: step, t_start: 62.0148587007, amplitude: 2.5}
