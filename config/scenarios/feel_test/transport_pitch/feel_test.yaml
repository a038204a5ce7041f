# Written by yoke_feel_test --write-scenario: the feel test's rig (a spring 8 N.m/rad and damper 1 N.m.s/rad
# to the commanded path) as the pilot model, every test one after the other from 2 s (docs/force_feel.md).
name: feel_test_transport_pitch
description: "feel test rig: static@2 moderate@44.7383530632 rapid@51.7383530632 release_positive@56.7383530632 release_negative@70.2383530632 trim_up@83.7383530632 trim_down@90.7383530632"
controller: config/controllers/pd.yaml
duration: 97.7383530632
pilot:
  impedance: {Jp: 0.0, Dp: 1, Kp: 8}
  events:
    - {type: clench, t: 62.2383530632, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
    - {type: clench, t: 70.2383530632, rise_time: 0.0, Jp: 0.0, Dp: 1, Kp: 8}
    - {type: clench, t: 75.7383530632, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
  torque:
    - {shape: ramp_hold, t_start: 4, ramp_time: 9.9345882658, amplitude: 8.98}
    - {shape: step, t_start: 4, duration: 9.9345882658, amplitude: 0.112989081175}
    - {shape: ramp_hold, t_start: 13.9345882658, ramp_time: 19.8691765316, amplitude: -17.21}
    - {shape: step, t_start: 13.9345882658, duration: 19.8691765316, amplitude: -0.10827071754}
    - {shape: ramp_hold, t_start: 33.8037647974, ramp_time: 9.9345882658, amplitude: 8.23}
    - {shape: step, t_start: 33.8037647974, duration: 9.9345882658, amplitude: 0.103552353905}
    - {shape: ramp_hold, t_start: 46.7383530632, ramp_time: 1, amplitude: 8.98}
    - {shape: step, t_start: 46.7383530632, duration: 1, amplitude: 1.1225}
    - {shape: ramp_hold, t_start: 47.7383530632, ramp_time: 2, amplitude: -17.21}
    - {shape: step, t_start: 47.7383530632, duration: 2, amplitude: -1.075625}
    - {shape: ramp_hold, t_start: 49.7383530632, ramp_time: 1, amplitude: 8.23}
    - {shape: step, t_start: 49.7383530632, duration: 1, amplitude: 1.02875}
    - {shape: ramp_hold, t_start: 53.7383530632, ramp_time: 0.5, amplitude: 8.98}
    - {shape: step, t_start: 53.7383530632, duration: 0.5, amplitude: 2.245}
    - {shape: ramp_hold, t_start: 54.2383530632, ramp_time: 1, amplitude: -17.21}
    - {shape: step, t_start: 54.2383530632, duration: 1, amplitude: -2.15125}
    - {shape: ramp_hold, t_start: 55.2383530632, ramp_time: 0.5, amplitude: 8.23}
    - {shape: step, t_start: 55.2383530632, duration: 0.5, amplitude: 2.0575}
    - {shape: ramp_hold, t_start: 58.7383530632, ramp_time: 1.5, amplitude: 3.58}
    - {shape: step, t_start: 58.7383530632, duration: 1.5, amplitude: 0.298333333333}
    - {shape: step, t_start: 62.2383530632, amplitude: -3.58}
    - {shape: ramp_hold, t_start: 72.2383530632, ramp_time: 1.5, amplitude: -3.37}
    - {shape: step, t_start: 72.2383530632, duration: 1.5, amplitude: -0.280833333333}
    - {shape: step, t_start: 75.7383530632, amplitude: 3.37}
