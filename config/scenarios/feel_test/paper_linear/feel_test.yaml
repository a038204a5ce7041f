# Written by yoke_feel_test --write-scenario: the feel test's rig (a spring 8 N.m/rad and damper 1 N.m.s/rad
# to the commanded path) as the pilot model, every test one after the other from 2 s (docs/force_feel.md).
name: feel_test_paper_linear
description: "feel test rig: static@2 moderate@88.7758040957 rapid@95.7758040957 release_positive@100.775804096 release_negative@137.691730632 trim_up@174.607657168 trim_down@204.88038444"
controller: config/controllers/pd.yaml
duration: 235.153111713
pilot:
  impedance: {Jp: 0.0, Dp: 1, Kp: 8}
  events:
    - {type: clench, t: 106.275804096, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
    - {type: clench, t: 137.691730632, rise_time: 0.0, Jp: 0.0, Dp: 1, Kp: 8}
    - {type: clench, t: 143.191730632, rise_time: 0.0, Jp: 0.0, Dp: 0.0, Kp: 0.0}
  torque:
    - {shape: ramp_hold, t_start: 4, ramp_time: 20.9439510239, amplitude: 4.5}
    - {shape: step, t_start: 4, duration: 20.9439510239, amplitude: 0.0268573966468}
    - {shape: ramp_hold, t_start: 24.9439510239, ramp_time: 41.8879020479, amplitude: -9}
    - {shape: step, t_start: 24.9439510239, duration: 41.8879020479, amplitude: -0.0268573966468}
    - {shape: ramp_hold, t_start: 66.8318530718, ramp_time: 20.9439510239, amplitude: 4.5}
    - {shape: step, t_start: 66.8318530718, duration: 20.9439510239, amplitude: 0.0268573966468}
    - {shape: ramp_hold, t_start: 90.7758040957, ramp_time: 1, amplitude: 4.5}
    - {shape: step, t_start: 90.7758040957, duration: 1, amplitude: 0.5625}
    - {shape: ramp_hold, t_start: 91.7758040957, ramp_time: 2, amplitude: -9}
    - {shape: step, t_start: 91.7758040957, duration: 2, amplitude: -0.5625}
    - {shape: ramp_hold, t_start: 93.7758040957, ramp_time: 1, amplitude: 4.5}
    - {shape: step, t_start: 93.7758040957, duration: 1, amplitude: 0.5625}
    - {shape: ramp_hold, t_start: 97.7758040957, ramp_time: 0.5, amplitude: 4.5}
    - {shape: step, t_start: 97.7758040957, duration: 0.5, amplitude: 1.125}
    - {shape: ramp_hold, t_start: 98.2758040957, ramp_time: 1, amplitude: -9}
    - {shape: step, t_start: 98.2758040957, duration: 1, amplitude: -1.125}
    - {shape: ramp_hold, t_start: 99.2758040957, ramp_time: 0.5, amplitude: 4.5}
    - {shape: step, t_start: 99.2758040957, duration: 0.5, amplitude: 1.125}
    - {shape: ramp_hold, t_start: 102.775804096, ramp_time: 1.5, amplitude: 1.8}
    - {shape: step, t_start: 102.775804096, duration: 1.5, amplitude: 0.15}
    - {shape: step, t_start: 106.275804096, amplitude: -1.8}
    - {shape: ramp_hold, t_start: 139.691730632, ramp_time: 1.5, amplitude: -1.8}
    - {shape: step, t_start: 139.691730632, duration: 1.5, amplitude: -0.15}
    - {shape: step, t_start: 143.191730632, amplitude: 1.8}
