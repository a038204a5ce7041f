# Feel inputs of config/scenarios/feel_q_schedule.yaml (scripts/feel_player.py; keys in its header).
profile: transport_pitch
timeline:
  - {from: 0.2, to: 1.5, flight: {q: 0, airspeed: 20, on_ground: true}}
  - {from: 1.5, to: 3, flight: {q: 1000, airspeed: 30, on_ground: false}}
  - {from: 3, to: 4.5, flight: {q: 2000, airspeed: 40, on_ground: false}}
  - {from: 4.5, to: 6, flight: {q: 3000, airspeed: 50, on_ground: false}}
  - {from: 6, to: 7.5, flight: {q: 4000, airspeed: 60, on_ground: false}}
  - {from: 7.5, to: 9, flight: {q: 5000, airspeed: 70, on_ground: false}}
  - {from: 9, to: 10.5, flight: {q: 6000, airspeed: 80, on_ground: false}}
  - {from: 10.5, to: 12, flight: {q: 7000, airspeed: 90, on_ground: false}}
  - {from: 12, to: 15, flight: {q: 8000, airspeed: 100, on_ground: false}}
