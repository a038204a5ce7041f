# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.
profile: transport_pitch
end: 9
coupling: spring
tool_args: [--controller, pd, --tests, "release_positive", --settle, 0.5, --release-record, 3]
tests:
  - {test: release_positive, from: 2, to: 9}
