# One sample of one yoke, published by the hardware node (real or mock) every control cycle.
# header.stamp is the sampling instant of the sensors.
std_msgs/Header header
uint64 cycle             # sample counter k, strictly increasing by 1 while the drive runs
uint32 run_id            # random per start of the hardware node, never 0: its cycles count from 0 again after a restart

float64 theta_y          # yoke angle from the potentiometer [rad]
float64 theta_m          # motor angle seen at the gear output (resolver / n) [rad]
float64 omega_y          # yoke angular rate, filtered difference of theta_y [rad/s]
float64 omega_m          # motor angular rate at the gear output [rad/s]
float64 torque_measured  # torque-sensor reading C_mes = k (theta_y - theta_m) [N.m]
float64 torque_applied   # motor torque actually applied this cycle, gear output side [N.m]
float64 motor_current    # motor phase current (q-axis) [A]

uint8 DRIVE_DISABLED = 0
uint8 DRIVE_ENABLED = 1
uint8 DRIVE_FAULT = 2
uint8 drive_state

# fault_bits: defence-in-depth events seen by the hardware side this cycle (bitwise OR)
uint32 FAULT_COMMAND_TIMEOUT = 1       # no fresh command for watchdog_cycles: torque forced to zero
uint32 FAULT_NONFINITE_COMMAND = 2     # a NaN or Inf command was rejected
uint32 FAULT_UNAUTHORIZED_COMMAND = 4  # a command from a publisher other than the configured controller was ignored
uint32 FAULT_TORQUE_CLAMPED = 8        # the hard torque clamp limited the command
uint32 FAULT_SAFETY_TRIP = 16          # the monitor has tripped: torque zero, drive disabled
uint32 FAULT_SENSOR = 32               # a sensor reading was invalid (non-finite or dropped out)
uint32 FAULT_DRIVE = 64                # the drive reported a fault
uint32 FAULT_VERDICT_STALE = 128       # no fresh monitor verdict (none yet, or older than safety.verdict_timeout): drive disabled
uint32 fault_bits

uint64 verdict_cycle     # the cycle judged by the newest monitor verdict in force (its age is cycle - verdict_cycle)
int64 trip_latency_cycles  # newest trip: cycles from the sample that violated a limit to the cycle the hardware zeroed
                          # the torque in because of it (-1: no trip applied yet); copied into safety/state
# Who holds the drive's commands this cycle (issue 19, core/hardware/command_authorization.h, hw/command_source):
# the hardware and the monitor take the command answering this state only from that node, and the suite's
# controller pauses (no command, its law stopped) while it does not hold them. Changes only while the drive is
# disabled with no enable pending.
uint8 COMMANDS_OWNER = 0      # the suite's controller (~authorized_publisher)
uint8 COMMANDS_STAND_IN = 1   # the stand-in (~handover_publisher, e.g. the identify node of a running suite)
uint8 command_holder
