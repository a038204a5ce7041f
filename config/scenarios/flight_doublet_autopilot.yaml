# A flight of the bench with the force feel and FlightGear's autopilot (scripts/fly_flightgear.sh, docs/flightgear.md),
# for flight.launch with profile:=light_aircraft_pitch: free yoke until FlightGear sends flight data (about 30 s after
# it starts), pitch doublets (pull then push, 1.5 N.m, 3 s each) at 45 s and 65 s; the script engages the KAP140's
# pitch axis at 80 s over FlightGear's telnet server, and the feel back-drives the yoke to the autopilot's elevator
# while the pilot's relaxed grip (Kp 5 N.m/rad) stays on it; at 100 s the pilot pushes 5 N.m for 1.5 s (about 3 N.m of it at the
# yoke), more than the profile's override_force (2 N.m) for longer than its override_time (0.3 s): the feel reports `overridden` and the
# bridge releases the autopilot. The admittance below is the feel without a profile (the profile replaces it).
# Keys and units: see include/active_yoke/core/config/scenario_config.h (ScenarioConfig).
name: flight_doublet_autopilot
description: "Flight with the feel and the autopilot: pitch doublets at 45 s and 65 s, hands relaxed while FlightGear's autopilot (engaged at 80 s by scripts/fly_flightgear.sh) back-drives the yoke, a 5 N.m push for 1.5 s at 100 s overrides it"
controller: ../controllers/pd.yaml
admittance:
  Ja: 0.3       # felt [kg.m^2]
  Da: 3.0       # [N.m.s/rad]
  Ka: 10.0      # [N.m/rad]
duration: 115.0  # [s]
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
    - shape: ramp_hold   # the override: the force on the yoke above the profile's override_force (2 N.m) for longer
      t_start: 100.0     # [s] than its override_time (0.3 s); the arm's own stiffness takes Kp x deflection of the push
      ramp_time: 0.3     # [s] (a 3 N.m push reached only 1.8 N.m at the yoke in the first flight: no override)
      amplitude: -5.0    # [N.m]
      duration: 1.5      # [s]
sensors:
  seed: 11
