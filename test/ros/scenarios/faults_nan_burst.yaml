# rostest monitor: every sensor reads NaN for 5 cycles from t = 1.0 s while the pilot pushes: shorter than
# safety.sensor_fault_time (10 ms), so no trip; the control law must resume without a kick.
sensor_dropout: {t_start: 1.0, duration: 0.005}
