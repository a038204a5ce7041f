# Written by yoke_feel_test --write-scenario: the feel test's simulator inputs (scripts/feel_player.py):
# on the ground at the plan's q, the trim commands of the trim-rate tests.
profile: transport_pitch
period: 0.01
timeline:
  - {from: 0.0, to: 10, flight: {q: 3000, on_ground: true}}
