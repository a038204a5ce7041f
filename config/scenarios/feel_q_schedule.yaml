# Force feel (issue 20): q scheduling on transport_pitch, flown by both yokes (scripts/sim.sh feel_q_schedule). The
# pilot's 1 N.m, 0.5 Hz sine on a free yoke while q rises from 0 (taxi) to 8000 Pa in steps of 1000 Pa every
# 1.5 s: the gradient scale goes 0.6 -> 1.8 and the yoke's swing shrinks, without a bump at any step (q is
# low-passed). Inputs: config/scenarios/feel/feel_q_schedule.yaml.
name: feel_q_schedule
description: "feel: transport_pitch, 1 N.m 0.5 Hz pilot sine, q 0 -> 8000 Pa in 1000 Pa steps every 1.5 s"
controller: ../controllers/pd.yaml
admittance: {Ja: 0.4, Da: 1.2, Ka: 8.0}   # for the core simulation (step 1 of sim.sh): the profile's linear part at q_default
duration: 15.0
pilot:
  impedance: {Jp: 0.01, Dp: 0.5, Kp: 0.0}
  torque:
    - {shape: sine, t_start: 0.5, amplitude: 1.0, frequency_hz: 0.5}
