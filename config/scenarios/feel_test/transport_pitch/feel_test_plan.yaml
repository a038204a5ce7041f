# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.
profile: transport_pitch
end: 97.7383530632
tool_args: [--controller, pd]
tests:
  - {test: static, from: 2, to: 44.7383530632}
  - {test: moderate, from: 44.7383530632, to: 51.7383530632}
  - {test: rapid, from: 51.7383530632, to: 56.7383530632}
  - {test: release_positive, from: 56.7383530632, to: 70.2383530632}
  - {test: release_negative, from: 70.2383530632, to: 83.7383530632}
  - {test: trim_up, from: 83.7383530632, to: 90.7383530632}
  - {test: trim_down, from: 90.7383530632, to: 97.7383530632}
