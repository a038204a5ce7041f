# Force feel (issue 20): autopilot back-drive with an override on transport_pitch, flown by both yokes
# (scripts/sim.sh feel_autopilot). The autopilot engages at 1 s holding +0.1 rad, moves to -0.05 rad at 5 s: the
# yoke follows under the pilot's relaxed hands; at 9 s the pilot pushes 4.5 N.m nose-down for 1.5 s, above the
# override force (3 N.m) for longer than override_time: FeelState says "overridden" (latched); the autopilot
# disengages at 12 s and engages again at 13 s at 0 rad. Inputs: config/scenarios/feel/feel_autopilot.yaml.
name: feel_autopilot
description: "feel: transport_pitch, autopilot back-drive 1-12 s, pilot override push at 9 s, re-engaged at 13 s"
controller: ../controllers/pd.yaml
admittance: {Ja: 0.4, Da: 1.2, Ka: 8.0}   # for the core simulation (step 1 of sim.sh): the profile's linear part at q_default
duration: 17.0
pilot:
  impedance: {Jp: 0.01, Dp: 1.0, Kp: 0.0}
  torque:
    - {shape: step, t_start: 9.0, duration: 1.5, amplitude: -4.5}
