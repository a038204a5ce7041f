# The paper's linear feel: Yref = 1 / (Ja s^2 + Da s + Ka) with the sec. 3.2 values of config/yoke.yaml, as a
# force-feel profile (no breakout, friction, stops or cues). Also the safe profile the feel falls back to when
# the simulator link is lost. Keys and units: docs/force_feel.md.
name: paper_linear
description: the paper's linear mass-spring-damper, Ja 1 kg.m^2, Da 0.44 N.m.s/rad, Ka 1 N.m/rad
inertia: 1.0           # Ja, felt with yoke compensation [kg.m^2]
blend_time: 1.0        # a switch to this profile is blended over this time [s]
travel: 0.5            # the static test sweeps +-travel [rad]
force:
  gradient: 1.0        # linear spring [N.m/rad]
  damping: 0.44        # viscous damping [N.m.s/rad]
trim: {rate: 0.01, neutral_min: -0.5, neutral_max: 0.5}  # slow trim: the free yoke (period 6.4 s) follows it [rad/s], [rad]
