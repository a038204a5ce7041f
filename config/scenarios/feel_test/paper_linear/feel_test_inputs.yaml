# Written by yoke_feel_test --write-scenario: the feel test's simulator inputs (scripts/feel_player.py):
# on the ground at the plan's q, the trim commands of the trim-rate tests.
profile: paper_linear
period: 0.01
timeline:
  - {from: 0.0, to: 236.153111713, flight: {q: 0, on_ground: true}}
  - {from: 176.607657168, to: 203.88038444, trim: {command: 1}}
  - {from: 206.88038444, to: 234.153111713, trim: {command: -1}}
