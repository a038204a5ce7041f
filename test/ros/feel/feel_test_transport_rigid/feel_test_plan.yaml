# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.
profile: transport_pitch
end: 22.5
tool_args: [--controller, pd, --tests, "release_positive,trim_up"]
tests:
  - {test: release_positive, from: 2, to: 15.5}
  - {test: trim_up, from: 15.5, to: 22.5}
