# Feel inputs of config/scenarios/feel_autopilot.yaml (scripts/feel_player.py; keys in its header).
profile: transport_pitch
timeline:
  - {from: 0.2, to: 17.0, flight: {q: 3000.0, airspeed: 70.0, on_ground: false}}
  - {from: 1.0, to: 5.0, autopilot: {engaged: true, position: 0.1}}
  - {from: 5.0, to: 12.0, autopilot: {engaged: true, position: -0.05}}
  - {from: 12.0, to: 13.0, autopilot: {engaged: false, position: 0.0}}
  - {from: 13.0, to: 17.0, autopilot: {engaged: true, position: 0.0}}
