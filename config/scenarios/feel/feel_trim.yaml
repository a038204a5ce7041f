# Feel inputs of config/scenarios/feel_trim.yaml (scripts/feel_player.py; keys in its header).
profile: light_aircraft_pitch
timeline:
  - {from: 0.2, to: 15.0, flight: {q: 0.0, airspeed: 40.0, on_ground: false}}
  - {from: 3.0, to: 8.0, trim: {command: 1}}
  - {from: 8.0, to: 10.0, trim: {command: 0}}
  - {from: 10.0, to: 10.5, trim: {release: true}}
  - {from: 10.5, to: 12.0, trim: {command: 0}}
  - {from: 12.0, to: 15.0, trim: {target: 0.0}}
