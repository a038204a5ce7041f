# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.
profile: light_aircraft_pitch
end: 15.5
tool_args: [--controller, pd, --tests, "release_positive"]
tests:
  - {test: release_positive, from: 2, to: 15.5}
