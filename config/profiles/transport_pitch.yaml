# A transport's pitch axis (an irreversible, artificial-feel control): the gradient and damping scheduled on
# dynamic pressure q (a feel unit's q-pot), a breakout, soft stops, a stick shaker gated by the stall warning in
# the air, buffet, ground roll on the runway, autopilot back-drive with an override. Keys and units:
# docs/force_feel.md.
name: transport_pitch
description: transport pitch axis, q-scheduled gradient and damping, shaker, buffet, ground roll, autopilot back-drive
inertia: 0.4           # Ja [kg.m^2]
blend_time: 1.5        # [s]
travel: 0.45           # [rad]
force:
  breakout: {force: 0.5, width: 0.01}
  gradient:
    positive: [{to: 0.15, slope: 8.0}, {to: 0.6, slope: 12.0}]
    negative: [{to: -0.15, slope: 7.0}, {to: -0.6, slope: 10.0}]
  damping: 1.2
  friction: {force: 0.08, velocity: 0.05}
  soft_stops: {start_positive: 0.5, start_negative: -0.5, stiffness: 60.0, width: 0.05}
trim: {rate: 0.02, jump_rate: 0.2, release_time: 0.05, neutral_min: -0.3, neutral_max: 0.3}
autopilot: {max_rate: 0.15, smoothing_time: 0.15, engage_time: 1.0, override_force: 3.0, override_time: 0.4}
schedule:
  filter_time: 0.5     # q low-pass before the table [s]
  q_default: 3000.0    # q assumed before the first input, and the feel test's default [Pa]
  points:              # q [Pa] -> gradient and damping scales [-]
    - {q: 0.0,    gradient_scale: 0.6, damping_scale: 0.8}
    - {q: 3000.0, gradient_scale: 1.0, damping_scale: 1.0}
    - {q: 8000.0, gradient_scale: 1.8, damping_scale: 1.4}
shaker: {enabled: true, frequency_hz: 14.0, amplitude: 0.5, attack_time: 0.1, release_time: 0.1, phase: air}
buffet: {enabled: true, center_hz: 8.0, bandwidth_hz: 4.0, rms: 0.1, phase: air}
ground_roll: {enabled: true, center_hz: 25.0, bandwidth_hz: 15.0, rms: 0.05, phase: ground}
