# Force feel (issue 20): trim on light_aircraft_pitch, flown by both yokes (scripts/sim.sh feel_trim). The pilot
# holds a 1 N.m pull; trim up (0.03 rad/s) from 3 s to 8 s moves the neutral toward the held yoke and the force
# the pilot must hold falls; a trim release (10-10.5 s) resets the force around where the yoke is; a commanded
# trim position (0 rad) at 12 s slews back at jump_rate. The inputs: config/scenarios/feel/feel_trim.yaml.
name: feel_trim
description: "feel: light_aircraft_pitch, 1 N.m pull held, trim up 3-8 s, trim release at 10 s, trim to 0 at 12 s"
controller: ../controllers/pd.yaml
admittance: {Ja: 0.15, Da: 0.5, Ka: 6.0}  # for the core simulation (step 1 of sim.sh): the profile's linear part
duration: 15.0
pilot:
  impedance: {Jp: 0.01, Dp: 2.0, Kp: 0.0}   # [kg.m^2], [N.m.s/rad], [N.m/rad]
  torque:
    - {shape: ramp_hold, t_start: 1.0, ramp_time: 0.5, amplitude: 1.0, duration: 13.0}   # [s], [s], [N.m], [s]
