# The force-feedback yoke bench: identified plant, loop timing, drive and safety limits.
# Loaded by active_yoke::loadYokeConfig (src/core/config.cpp). SI units everywhere; each value names its unit.
# Required keys: plant.{k, f, Jm, Jy, gear_ratio}, rate_hz, motor_kt. Every other key falls back to the
# defaults documented in include/active_yoke/core/config.h. Unknown keys are an error.

plant:                 # two-mass spring model, eq. (1); identified values of sec. 2 of the paper
  k: 800.0             # torque-sensor stiffness [N.m/rad]
  f: 2.5               # friction/damping between motor and yoke [N.m.s/rad]
  Jm: 0.16             # motor inertia seen at the gear output, Jm_i n^2 [kg.m^2]
  Jy: 0.03             # yoke inertia [kg.m^2]
  gear_ratio: 100      # n, motor turns per yoke turn [-]

rate_hz: 1000.0        # control loop rate, T = 1 ms as on the paper's xPC target [Hz]
command_delay: 1       # the command computed at sample k acts from k + 1 (one CAN/drive cycle) [samples]

# Motor-side torque constant: current = C_m / (n kt) = C_m / 10 A for C_m at the gear output. 0.1 N.m/A is
# typical of a 100-200 W brushless servo whose rotor inertia (Jm / n^2 = 1.6e-5 kg.m^2) matches plant.Jm.
motor_kt: 0.1          # [N.m/A], motor side

# Controller clamp on C_m at the gear output: the pilot-safety limit (about twice the torques a pilot
# applies in normal use). It maps to 2 A; the monitor's peak limit (safety.peak_current) sits just below it,
# so a loop that stays saturated trips the monitor within the peak tolerance time.
torque_limit: 20.0     # [N.m]
smoothing_time: 0.2    # time constant of live impedance changes, so a new Ja/Da/Ka is never a step [s]
fade_in_time: 0.5      # the admittance input ramps in over this time after enable (no jump at start) [s]
tare_on_start: true    # remove the torque-sensor offset read at enable (the yoke must be released then) [-]
enable_torque_max: 1.0 # no enable while |C_mes| is above this: a held yoke would be tared and run away on release [N.m]
resume_time: 0.05      # the commanded torque ramps in over this after an enable, and after a rejected (non-finite) input over as long as the gap lasted, this at most [s]

admittance:            # start-up reference admittance Yref = 1 / (Ja s^2 + Da s + Ka), sec. 3.2 values
  Ja: 1.0              # apparent inertia: with compensate_yoke the inertia the pilot FEELS [kg.m^2]
  Da: 0.44             # apparent damping [N.m.s/rad]
  Ka: 1.0              # apparent stiffness [N.m/rad]
  # The torque sensor sits between motor and yoke: without compensation the pilot feels Ja + Jy (at Ja = 0.1,
  # 30 % more inertia than asked for), the sensor misses the friction torque, and the servo lags the reference.
  # With it the admittance model runs Ja - plant.Jy and feeds forward its rate (lead f/k + the servo's velocity
  # lag), so every Ja here, in admittance_limits and in live requests is the felt one (docs/robustness.md).
  # The Fig. 7 scenario turns it off (yoke_overrides.compensate_yoke: false, launch arg compensate_yoke:=false):
  # the paper's Ja is the admittance model's.
  compensate_yoke: true   # [-]; true: every Ja is the felt one; false: Ja is the admittance model's, the paper's setting

admittance_limits:     # what an operator may request live; the paper's objective is Ja = 0.1 kg.m^2
  Ja_min: 0.05         # half the paper's performance objective: below it the pilot coupling is unsafe [kg.m^2]
  Ja_max: 10.0         # [kg.m^2]
  Da_min: 0.0          # [N.m.s/rad]
  Da_max: 50.0         # [N.m.s/rad]
  Ka_min: 0.0          # 0 = no spring, pure inertia and damping [N.m/rad]
  Ka_max: 200.0        # [N.m/rad]

safety:
  # The current limits are the bench's safety thresholds (the paper's "security switch"), set against the
  # 20 N.m controller clamp rather than at the motor's ratings (which lie far above any torque a pilot should
  # feel): with current = C_m / (n kt) = C_m / 10, the clamp is 2.0 A. A loop that sits at its clamp for more
  # than the tolerance time is a loop in trouble (Fig. 7), so the peak limit lies just below the clamp, and the
  # continuous (I2t) limit at 10 N.m, a torque a pilot can hold against for long.
  peak_current: 1.8          # 18 N.m at the gear output; trips when exceeded for longer than the tolerance [A]
  peak_tolerance_time: 0.02  # |i| may exceed peak_current this long (20 loop cycles) before a trip [s]
  continuous_current: 1.0    # 10 N.m sustained; the I2t threshold [A]
  i2t_time_constant: 2.0     # I2t trips when the integral of (i^2 - Ic^2) exceeds (Ipeak^2 - Ic^2) * this [s]
  torque_sensor_max: 40.0    # torque-sensor rated range: above it the reading is an overload [N.m]
  theta_max: 1.6             # |theta_y| limit, about 92 deg: the sec. 3.2 step (1 N.m, Ka = 1 N.m/rad, zeta 0.22) overshoots to 1.49 rad [rad]
  omega_max: 10.0            # |omega_y| limit, far above a pilot's hand speeds (about 3 rad/s) [rad/s]
  state_timeout: 0.02        # hardware state older than 20 cycles is stale [s]
  deadline_miss_cycles: 10   # consecutive cycles without a command before the monitor trips [cycles]
  watchdog_cycles: 5         # hardware side: cycles without a fresh command -> zero torque [cycles], <= 50 ms worth
  sensor_fault_time: 0.01    # a sensor fault flagged by the hardware (FAULT_SENSOR) lasting longer trips [s]
  verdict_timeout: 0.02      # hardware and controller: a monitor verdict older than this disables the drive [s]
  hard_torque_clamp: 25.0    # hardware-side clamp on any command, above torque_limit [N.m]
  # The instability detector (docs/safety.md sec. 2): band energy of omega_y. Its band must cover the modes that
  # go unstable, as `yoke_analysis modes` computes them: the clench mode of a stiff pilot (Kp 100-400 N.m/rad,
  # the pilot_envelope's Jp and Dp) at Ja 0.05-0.2 kg.m^2 lies at 2.3-6.7 Hz uncompensated (Fig. 7's: 4.6 Hz),
  # 3.7-27 Hz compensated, for pd and hinf; the mu peak at 15-25 Hz. test_detector_band checks it. The low corner
  # sits just below the lowest of them, above normal flying (pilot motion up to about 1.5 Hz, docs/safety.md).
  oscillation:
    band_low_hz: 2.2         # 4th-order Butterworth high-pass corner [Hz]
    band_high_hz: 40.0       # 2nd-order Butterworth low-pass corner, < 0.45 rate_hz [Hz]
    window: 0.25             # mean-square window and growth block: about one period of the lowest mode [s]
    rms_threshold: 1.0       # band-passed omega_y RMS at the trip level [rad/s]
    growth_ratio: 1.5        # block energy / previous block counted as growth [-]; 0 = off, else > 1
    growth_min_level: 0.05   # growth counts for blocks at or above this fraction of the trip energy [-]
    growth_blocks: 3         # consecutive growing blocks to trip [-]
  plausibility:              # theta_y, theta_m and C_mes against each other (C_mes = plant.k (theta_y - theta_m) + offsets): a frozen or stuck channel trips SENSOR_FAULT
    enabled: true            # [-]
    torque_tolerance: 2.0    # |C_mes - k (theta_y - theta_m)| may leave its start-up value by this (2.5 mrad of sensor twist) [N.m]
    relative_tolerance: 0.2  # ... plus this fraction of |C_mes| (the error of plant.k) [-]
    sample_skew: 0.001       # ... plus k |omega_y| times this: the drive and the sensor module sample up to a cycle apart [s]
    time: 0.02               # the disagreement must last this long (20 cycles) to trip [s]
    frozen_time: 0.05        # theta_y bit-identical for this long ... [s]
    frozen_travel: 0.02      # ... while theta_m travels more than this trips (16 N.m of sensor twist unaccounted for) [rad]

# Pilot envelope of the safe-impedance check (include/active_yoke/core/robust/safe_impedance.h): a live or
# start-up (Ja, Da, Ka) is accepted only if Ja >= margin_factor * Ja_min(Da, Ka), Ja_min being the smallest Ja
# for which the sampled loop is stable for EVERY pilot Jp in [0, Jp_max], Kp in [0, Kp_max], Dp in [Dp_min, Dp_max].
# Why no stiffness: with the arm's 2..400 N.m/rad (sec. 3.3) in the box, no Ja up to 10 kg.m^2 is safe for any
# shipped controller (PD unstable from Kp ~ 15 N.m/rad, hinf from ~ 11 N.m/rad, at every Ja), so the check
# would refuse everything, the default start-up included. The clench is the monitor's job (docs/safety.md); the
# paper too restricts its robustness analysis to the pilot inertia (sec. 3.3). Why damping from 0: the yoke is
# released (Jp = Kp = Dp = 0) as often as it is held, and the arm's damping (nominal 5.5 N.m.s/rad) is what
# limits Ja for the PD loop. Safe Ja (1.2 Ja_min) at Da 0.44, Ka 1 (docs/robustness.md section 6): with yoke
# compensation (felt Ja, as shipped) PD 0.1005 kg.m^2 (Ja = 0.1 refused by a hair), hinf 0.047 (Ja = 0.1
# accepted: Fig. 15); without it (the paper's Ja, Fig. 7) PD 0.189 (Ja = 0.1 refused: the paper's Fig. 7
# instability), hinf refused at 0.1 too (it was designed for the compensated loop).
pilot_envelope:
  Jp_max: 0.06         # worst-case arm inertia found by the paper's mu analysis (sec. 4.3) [kg.m^2]
  Kp_max: 0.0          # stiffness not in the envelope (see above): a clench is caught by the monitor [N.m/rad]
  Dp_min: 0.0          # released yoke [N.m.s/rad]
  Dp_max: 10.0         # about twice the nominal arm damping 5.5 N.m.s/rad of sec. 3.3 [N.m.s/rad]
  margin_factor: 1.2   # safety factor on Ja: safe iff Ja >= 1.2 Ja_min(Da, Ka) (20 % above the stability edge) [-]
