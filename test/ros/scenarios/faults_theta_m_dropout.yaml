# rostest monitor: the motor encoder (theta_m) alone reads NaN from t = 1.0 s for 0.5 s, flagged FAULT_SENSOR: the
# monitor must trip (REASON_SENSOR_FAULT) once the fault has lasted safety.sensor_fault_time.
sensor_dropout: {t_start: 1.0, duration: 0.5, channel: theta_m}
