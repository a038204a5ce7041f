# rostest campaign_can: the pilot pushes +0.5 N.m from t = 0.2 s and holds it (no pilot impedance): the drive holds
# the yoke against it with a steady nonzero torque (about -0.5 N.m, 16 per mille), so cycles to zero torque can be
# measured at the drive. 0.5 N.m stays below enable_torque_max (1 N.m): hw/enable is not refused as a held yoke.
name: campaign_can_push
description: "rostest campaign_can: +0.5 N.m pilot torque from t = 0.2 s, held"
controller: config/controllers/pd.yaml
duration: 600.0   # [s]
pilot:
  torque:
    - shape: step
      t_start: 0.2     # [s]
      amplitude: 0.5   # [N.m]
