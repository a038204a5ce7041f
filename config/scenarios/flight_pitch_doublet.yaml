# A pilot model flying a pitch doublet through the yoke, for flight.launch with FlightGear (scripts/fly_flightgear.sh,
# docs/flightgear.md): free yoke until FlightGear sends flight data (about 30 s after it starts), then pull 1.5 N.m
# for 3 s, push 1.5 N.m for 3 s, release; the same again 20 s later. Ka = 10 N.m/rad makes 1.5 N.m about 0.15 rad,
# 43 % of the 0.35 rad elevator travel of config/flightgear/c172p.yaml.
# Keys and units: see include/active_yoke/core/config/scenario_config.h (ScenarioConfig).
name: flight_pitch_doublet
description: "Flight: a pilot's pitch doublet (pull then push, 1.5 N.m, 3 s each) at 45 s and 65 s, PD, Ja 0.3, Da 3, Ka 10"
controller: ../controllers/pd.yaml
admittance:
  Ja: 0.3       # felt [kg.m^2]
  Da: 3.0       # [N.m.s/rad]
  Ka: 10.0      # [N.m/rad]
duration: 100.0  # [s]
pilot:
  impedance:    # a relaxed grip
    Jp: 0.01    # [kg.m^2]
    Dp: 5.5     # [N.m.s/rad]
    Kp: 5.0     # [N.m/rad]
  torque:
    - shape: ramp_hold   # pull
      t_start: 45.0      # [s]
      ramp_time: 0.5     # [s]
      amplitude: 1.5     # [N.m]
      duration: 3.0      # [s]
    - shape: ramp_hold   # push
      t_start: 48.5      # [s]
      ramp_time: 0.5     # [s]
      amplitude: -1.5    # [N.m]
      duration: 3.0      # [s]
    - shape: ramp_hold
      t_start: 65.0      # [s]
      ramp_time: 0.5     # [s]
      amplitude: 1.5     # [N.m]
      duration: 3.0      # [s]
    - shape: ramp_hold
      t_start: 68.5      # [s]
      ramp_time: 0.5     # [s]
      amplitude: -1.5    # [N.m]
      duration: 3.0      # [s]
sensors:
  seed: 11
