# Feel inputs of config/scenarios/feel_shaker.yaml (scripts/feel_player.py; keys in its header).
profile: transport_pitch
timeline:
  - {from: 0.2, to: 4.0, flight: {q: 4000.0, airspeed: 80.0, on_ground: false}}
  - {from: 4.0, to: 7.0, flight: {q: 4000.0, airspeed: 80.0, on_ground: false, stall_warning: true}}
  - {from: 7.0, to: 9.0, flight: {q: 4000.0, airspeed: 80.0, on_ground: false}}
