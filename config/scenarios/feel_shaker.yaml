# Force feel (issue 20): the stick shaker of transport_pitch, flown by both yokes (scripts/sim.sh feel_shaker).
# In the air at q = 4000 Pa, the pilot pulls 2 N.m from 1 s; the stall warning is on from 4 s to 7 s: the shaker
# (14 Hz, 0.5 N.m) fades in and out; at 9 s the flight link is lost: every cue stays off and q returns to the
# profile's default. Inputs: config/scenarios/feel/feel_shaker.yaml.
name: feel_shaker
description: "feel: transport_pitch, 2 N.m pull, stall warning 4-7 s (shaker), flight link lost at 9 s"
controller: ../controllers/pd.yaml
admittance: {Ja: 0.4, Da: 1.2, Ka: 8.0}   # for the core simulation (step 1 of sim.sh): the profile's linear part at q_default
duration: 12.0
pilot:
  impedance: {Jp: 0.01, Dp: 3.0, Kp: 5.0}
  torque:
    - {shape: ramp_hold, t_start: 1.0, ramp_time: 1.0, amplitude: 2.0, duration: 10.0}
