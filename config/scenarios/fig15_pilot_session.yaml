# Fig. 15 of the paper: a structured H-infinity controller with Yref = 1/(0.1 s^2 + 0.44 s + 1) under a pilot
# solicitation: a push (ramp and hold, then release), a clench at 5 s and a periodic excitation between 8 and
# 12 s. The paper reports the loop stays stable throughout.
# The controller is OUR synthesized one (config/controllers/hinf.yaml, the felt-objective design, run with the
# shipped yoke compensation: Ja = 0.1 is the felt inertia); the paper's eq. (5) as printed is
# nominally unstable on the eq. (1) plant (docs/robustness.md) and the safe-impedance check refuses it at every
# Ja. To compare, run `yoke_sim ... --controller config/controllers/hinf_paper.yaml` (it stays bounded here only
# thanks to the pilot's damping).
# Keys and units: see include/active_yoke/core/config.h (ScenarioConfig).
name: fig15_pilot_session
description: "Fig. 15: H-infinity (synthesized, hinf.yaml), Ja = 0.1 felt, pilot push, clench at 5 s, 1.5 Hz excitation 8-12 s"
controller: ../controllers/hinf.yaml
admittance:
  Ja: 0.1       # the paper's performance objective [kg.m^2]
  Da: 0.44      # [N.m.s/rad]
  Ka: 1.0       # [N.m/rad]
duration: 15.0  # [s]
pilot:
  impedance:    # relaxed grip (sec. 3.3: Dp about 5.5 N.m.s/rad, Kp from 2 to 400 N.m/rad)
    Jp: 0.01    # [kg.m^2]
    Dp: 5.5     # [N.m.s/rad]
    Kp: 5.0     # [N.m/rad]
  events:
    - type: clench   # stiffness and arm inertia rise over rise_time (raised cosine)
      t: 5.0         # [s]
      rise_time: 0.2 # [s]
      Jp: 0.05       # near the paper's worst case 0.06 [kg.m^2]
      Dp: 5.5        # [N.m.s/rad]
      Kp: 100.0      # [N.m/rad]
  torque:            # the pilot's intended torque, a sum of components
    - shape: ramp_hold   # push: 0 -> 1 N.m over 1 s from t = 1 s, held until t = 7 s, then released
      t_start: 1.0       # [s]
      ramp_time: 1.0     # [s]
      amplitude: 1.0     # [N.m]
      duration: 6.0      # [s]
    - shape: sine        # periodic excitation between 8 and 12 s
      t_start: 8.0       # [s]
      duration: 4.0      # [s]
      amplitude: 1.0     # [N.m]
      frequency_hz: 1.5  # [Hz]
sensors:             # modest bench-like imperfections
  seed: 7
  theta_y:           # potentiometer
    noise_std: 2.0e-4  # [rad]
    quantum: 1.0e-4    # [rad]
  theta_m:           # motor resolver seen at the gear output (65536 counts/turn / n = 100)
    noise_std: 0.0     # [rad]
    quantum: 9.6e-7    # 2 pi / 65536 / 100 [rad]
  torque:            # torque sensor
    offset: 0.0        # [N.m]
    noise_std: 0.01    # [N.m]
    quantum: 0.005     # [N.m]
