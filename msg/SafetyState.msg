# Monitor verdict for one yoke (latched topic: the last message is always available).
std_msgs/Header header
bool tripped

uint8 REASON_NONE = 0
uint8 REASON_PEAK_CURRENT = 1       # |i| above the peak limit for longer than the tolerance time
uint8 REASON_I2T = 2                # thermal I2t model over its limit (continuous current exceeded)
uint8 REASON_TORQUE_OVERLOAD = 3    # torque sensor beyond its rated range
uint8 REASON_POSITION_LIMIT = 4     # yoke angle beyond its limit
uint8 REASON_VELOCITY_LIMIT = 5     # yoke rate beyond its limit
uint8 REASON_STALE_STATE = 6        # no hardware state within the staleness timeout
uint8 REASON_DEADLINE_MISS = 7      # too many cycles without a command
uint8 REASON_INSTABILITY = 8        # oscillation detector: pilot-device coupling instability
uint8 REASON_NONFINITE = 9          # a non-finite value in the hardware state
uint8 REASON_DRIVE_FAULT = 10       # the drive reported a fault
uint8 REASON_SENSOR_FAULT = 11      # the hardware flagged a sensor fault (FAULT_SENSOR) for longer than safety.sensor_fault_time
uint8 reason
string detail            # human-readable explanation with the measured value and the limit
uint64 cycle             # YokeState.cycle at which the trip happened (0 when not tripped)
float64 current_rms      # RMS motor current over the monitor window [A]
float64 i2t_fraction     # thermal model state, 1.0 = trip level [-]
float64 oscillation_energy # band-pass energy of the yoke rate relative to its threshold, 1.0 = trip level [-]
int64 latency_cycles     # this trip's latency as the hardware measured it (YokeState.trip_latency_cycles): violating
                         # sample -> zero torque [cycles]; -1 while not tripped or not yet applied
float64 latency          # the same in seconds [s]
