# rostest monitor: every sensor reads NaN for 5 cycles from t = 0.8 s while the pilot pushes: shorter than
# safety.sensor_fault_time (10 ms), so no trip; the control law must resume without a kick.
sensor_dropout: {t_start: 0.8, duration: 0.005}
