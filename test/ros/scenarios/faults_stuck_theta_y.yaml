# rostest monitor: the potentiometer (theta_y) keeps its value of t = 0.9 s, while the pilot's push moves the
# yoke and the motor: finite, in range, unflagged; the monitor's plausibility check (theta_y against theta_m
# and C_mes) must trip SENSOR_FAULT (issue 18 item 4).
stuck_sensor: {t_start: 0.9, channel: theta_y}
