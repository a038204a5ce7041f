# Sustained 11 A (below the 12 A peak limit, above the 5 A continuous limit) from t = 0.8 s.
current_spike: {t_start: 0.8, duration: 1000.0, amplitude: 11.0}
