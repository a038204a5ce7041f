# rostest feel_shaker: the Fig. 7 admittance (Ja 0.1 kg.m^2 uncompensated with the PD: unsafe on purpose, run with
# safe_impedance:=false) as a linear feel profile with a strong stick shaker (1 N.m at 14 Hz, inside the
# detector's 2.2-40 Hz band) on the stall warning in any phase. Its yoke-rate RMS through the admittance,
# 1 N.m / (Ja 2 pi 14 Hz) / sqrt 2 = 0.08 rad/s, is 8 % of the detector's 1 rad/s threshold: within the cue check's
# 25 %, the case the check claims is never taken for an instability and never masks one.
name: rostest_fig7_shaker
description: Fig. 7 admittance (Ja 0.1, Da 0.44, Ka 1) with a 1 N.m 14 Hz stick shaker
inertia: 0.1
blend_time: 0.5
force:
  gradient: 1.0
  damping: 0.44
shaker: {enabled: true, frequency_hz: 14.0, amplitude: 1.0, attack_time: 0.1, release_time: 0.1, phase: any}
