# 15 A (above the 12 A peak limit) for 0.010 s only: shorter than peak_tolerance_time = 0.02 s, far below I2t.
current_spike: {t_start: 0.8, duration: 0.010, amplitude: 15.0}
