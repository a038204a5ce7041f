# rostest (fault campaign): a hand holds the yoke (Kp 20 N.m/rad) and pushes 2 N.m from t = 0.3 s to the end. With
# the campaign's feel (Ka 10 N.m/rad) the yoke settles at 2 / (Ka + Kp) = 0.067 rad and the motor holds about 0.67 N.m
# against the hand, steadily: every fault has torque to take off, and no sign change of it can be mistaken for the
# cut. With the drive off (limp) the hand alone holds the yoke at 0.1 rad, with nothing on the torque sensor, so
# the yoke can be enabled again (enable_torque_max) after each fault.
name: rostest_campaign_hold_push
description: "rostest: a holding hand (Kp 20) pushing 2 N.m from t = 0.3 s, held"
controller: config/controllers/pd.yaml
duration: 100.0   # [s]
pilot:
  impedance:
    Jp: 0.01    # [kg.m^2]
    Dp: 5.5     # [N.m.s/rad]
    Kp: 20.0    # [N.m/rad]
  torque:
    - shape: step
      t_start: 0.3     # [s]
      amplitude: 2.0   # [N.m]
