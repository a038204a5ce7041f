# rostest feel_switch: a negative damping, refused by the schema naming the key, the value and the range.
# A light aircraft's pitch axis (a C172-like yoke, scaled to the bench): a small breakout, a gradient that is
# firmer nose-up than nose-down and stiffens after the first 0.15 rad, some friction from the cable run, soft
# stops before the monitor's hard limit, electric trim. No q schedule (a reversible control whose feel the
# simulator's q does not set here), no shaker (a stall horn only). Keys and units: docs/force_feel.md.
name: rostest_bad_light
description: light aircraft pitch axis, breakout, two-slope asymmetric gradient, friction, soft stops, trim
inertia: 0.15          # Ja [kg.m^2]
blend_time: 1.0        # [s]
travel: 0.40           # static sweep +-0.40 rad, inside the soft stops [rad]
force:
  breakout: {force: 0.3, width: 0.01}      # breakout force [N.m], build-up width [rad]
  gradient:
    positive: [{to: 0.15, slope: 6.0}, {to: 0.6, slope: 9.0}]     # pull (nose up) [rad], [N.m/rad]
    negative: [{to: -0.15, slope: 5.0}, {to: -0.6, slope: 7.0}]   # push (nose down)
  damping: -1.0                            # refused: must be >= 0 [N.m.s/rad]
  friction: {force: 0.1, velocity: 0.05}   # Coulomb level [N.m], regularization speed [rad/s]
  soft_stops: {start_positive: 0.45, start_negative: -0.45, stiffness: 40.0, width: 0.05}  # [rad], [N.m/rad]
trim: {rate: 0.03, jump_rate: 0.3, release_time: 0.05, neutral_min: -0.25, neutral_max: 0.25}  # [rad/s], [s], [rad]
autopilot: {max_rate: 0.2, smoothing_time: 0.1, engage_time: 0.5, override_force: 2.0, override_time: 0.3}
