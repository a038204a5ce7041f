# rostest: a pilot torque step with no pilot impedance (the hand only pushes), ideal sensors. The mock uses the
# pilot model only (admittance, duration and controller here are required by the loader, ignored by the mock).
# With Yref = 1/(Ja s^2 + Da s + Ka) the yoke settles at C_p / Ka.
name: rostest_pilot_step
description: "rostest: 1 N.m pilot torque step at t = 1.0 s (after the 0.5 s fade-in), no pilot impedance"
controller: config/controllers/pd.yaml
duration: 3.0     # [s]
pilot:
  torque:
    - shape: step
      t_start: 1.0     # [s]
      amplitude: 1.0   # [N.m]
