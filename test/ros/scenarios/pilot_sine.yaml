# rostest (live reconfigure): a persistent 1 N.m, 0.5 Hz pilot torque so the admittance keeps moving and the
# impedance in force can be identified from controller/state before and after a live change.
name: rostest_pilot_sine
description: "rostest: 1 N.m 0.5 Hz sine pilot torque from t = 0.6 s, no pilot impedance"
controller: config/controllers/pd.yaml
duration: 10.0    # [s]
pilot:
  torque:
    - shape: sine
      t_start: 0.6       # [s]
      amplitude: 1.0     # [N.m]
      frequency_hz: 0.5  # [Hz]
