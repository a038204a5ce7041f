# rostest: a 2 N.m pilot push from t = 0.6 s, released at t = 1.05 s (during the injected current spike of
# faults_spike.yaml), so the motor holds a torque when the monitor trips, and the yoke, freed by the trip, is
# not pushed on past its travel limit before the reset that the test expects to succeed.
name: rostest_pilot_push_released
description: "rostest: 2 N.m pilot push from 0.6 s to 1.05 s, arm damping 2 N.m.s/rad"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  impedance:
    Dp: 2.0          # the arm's damping stays on the yoke: a limp yoke does not coast to its limit [N.m.s/rad]
  torque:
    - shape: step
      t_start: 0.6     # [s]
      duration: 0.45   # [s]
      amplitude: 2.0   # [N.m]
