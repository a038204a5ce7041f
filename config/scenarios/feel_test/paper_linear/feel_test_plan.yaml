# Written by yoke_feel_test --write-scenario: the plan the recorded session is analysed with.
profile: paper_linear
end: 235.153111713
tool_args: [--controller, pd]
tests:
  - {test: static, from: 2, to: 88.7758040957}
  - {test: moderate, from: 88.7758040957, to: 95.7758040957}
  - {test: rapid, from: 95.7758040957, to: 100.775804096}
  - {test: release_positive, from: 100.775804096, to: 137.691730632}
  - {test: release_negative, from: 137.691730632, to: 174.607657168}
  - {test: trim_up, from: 174.607657168, to: 204.88038444}
  - {test: trim_down, from: 204.88038444, to: 235.153111713}
