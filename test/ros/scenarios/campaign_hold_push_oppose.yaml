# rostest (fault campaign, the coupling's rows): the copilot's hand of campaign_hold_push.yaml, pushing the other way
# (-2 N.m from t = 0.3 s, held), so that the spring-coupled yokes stand apart and the coupling torque is steady.
name: rostest_campaign_hold_push_oppose
description: "rostest: a holding hand (Kp 20) pushing -2 N.m from t = 0.3 s, held"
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
      amplitude: -2.0  # [N.m]
