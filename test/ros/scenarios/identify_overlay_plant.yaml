# rostest (issue 19): an identified plant overlay, as identify.launch writes it (the issue's example truth, found
# by identify_sim.test), loaded with plant_overlay:= over config/yoke.yaml's plant.
plant:
  k: 650.0
  f: 3.1
  Jm: 0.19
  Jy: 0.036
  coulomb_friction: 0.15
  torque_offset: 0.05
  motor_kt: 0.104
intervals:
  k: [648.0, 652.0]
  f: [3.05, 3.15]
  Jm: [0.188, 0.192]
  Jy: [0.0356, 0.0364]
  coulomb_friction: [0.14, 0.16]
  torque_offset: [0.045, 0.055]
  motor_kt: [0.1039, 0.1041]
verdict: |
  (rostest fixture)
