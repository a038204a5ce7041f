# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.
profile: light_aircraft_pitch
end: 84.0148587007
tool_args: [--controller, pd]
tests:
  - {test: static, from: 2, to: 31.0148587007}
  - {test: moderate, from: 31.0148587007, to: 38.0148587007}
  - {test: rapid, from: 38.0148587007, to: 43.0148587007}
  - {test: release_positive, from: 43.0148587007, to: 56.5148587007}
  - {test: release_negative, from: 56.5148587007, to: 70.0148587007}
  - {test: trim_up, from: 70.0148587007, to: 77.0148587007}
  - {test: trim_down, from: 77.0148587007, to: 84.0148587007}
