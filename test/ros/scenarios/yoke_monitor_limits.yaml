# config/yoke.yaml with the monitor limits this test was written against (peak 12 A, continuous 5 A):
# the shipped limits (1.8 A / 1.0 A, just below the torque clamp) are exercised by test_monitored_simulation and fig7_clench.
# rostest copy of config/yoke.yaml with i2t_time_constant = 0.25 s so a sustained over-current trips in a
# fraction of a second of simulated time (the thermal model and everything else unchanged).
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
# applies in normal use). It maps to 2 A, well inside the drive's current limits below, which therefore
# act as a backstop against a drive or software fault, not as the normal operating limit.
torque_limit: 20.0     # [N.m]
smoothing_time: 0.2    # time constant of live impedance changes, so a new Ja/Da/Ka is never a step [s]
fade_in_time: 0.5      # the admittance input ramps in over this time after enable (no jump at start) [s]
tare_on_start: true    # remove the torque-sensor offset read at enable (the yoke must be released then) [-]
enable_torque_max: 1.0 # no enable while |C_mes| is above this (read by the monitor rostest) [N.m]
resume_time: 0.05      # the commanded torque ramps in over this after a rejected input [s]

admittance:            # start-up reference admittance Yref = 1 / (Ja s^2 + Da s + Ka), sec. 3.2 values
  Ja: 1.0              # apparent inertia [kg.m^2]
  Da: 0.44             # apparent damping [N.m.s/rad]
  Ka: 1.0              # apparent stiffness [N.m/rad]

admittance_limits:     # what an operator may request live; the paper's objective is Ja = 0.1 kg.m^2
  Ja_min: 0.05         # half the paper's performance objective: below it the pilot coupling is unsafe [kg.m^2]
  Ja_max: 10.0         # [kg.m^2]
  Da_min: 0.0          # [N.m.s/rad]
  Da_max: 50.0         # [N.m.s/rad]
  Ka_min: 0.0          # 0 = no spring, pure inertia and damping [N.m/rad]
  Ka_max: 200.0        # [N.m/rad]

safety:
  peak_current: 12.0         # drive peak current (about 2.4 x continuous, typical of servo drives) [A]
  peak_tolerance_time: 0.02  # |i| may exceed peak_current this long (20 loop cycles) before a trip [s]
  continuous_current: 5.0    # motor rated (thermal) current, the I2t threshold [A]
  i2t_time_constant: 2.0      # as config/yoke.yaml [s]
  torque_sensor_max: 40.0    # torque-sensor rated range: above it the reading is an overload [N.m]
  theta_max: 1.2             # |theta_y| mechanical travel limit, about 69 deg; the 1 N.m / Ka = 1 N.m/rad step test reaches 1 rad [rad]
  omega_max: 10.0            # |omega_y| limit, far above a pilot's hand speeds (about 3 rad/s) [rad/s]
  state_timeout: 0.02        # hardware state older than 20 cycles is stale [s]
  deadline_miss_cycles: 10   # consecutive cycles without a command before the monitor trips [cycles]
  watchdog_cycles: 5         # hardware side: cycles without a fresh command -> zero torque [cycles]
  hard_torque_clamp: 25.0    # hardware-side clamp on any command, above torque_limit [N.m]
  sensor_fault_time: 0.01    # FAULT_SENSOR lasting this long trips (read by the monitor rostest) [s]

pilot_envelope:
  Jp_max: 0.06         # worst-case arm inertia found by the paper's mu analysis (sec. 4.3) [kg.m^2]
  Kp_max: 0.0          # stiffness not in the envelope (see above): a clench is caught by the monitor [N.m/rad]
  Dp_min: 0.0          # released yoke [N.m.s/rad]
  Dp_max: 10.0         # about twice the nominal arm damping 5.5 N.m.s/rad of sec. 3.3 [N.m.s/rad]
  margin_factor: 1.2   # safety factor on Ja: safe iff Ja >= 1.2 Ja_min(Da, Ka) (20 % above the stability edge) [-]
