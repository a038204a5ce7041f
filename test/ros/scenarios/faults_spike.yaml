# 20 A added to the reported current for 0.1 s from t = 1.0 s (peak limit 12 A for 0.02 s -> trip).
current_spike: {t_start: 1.0, duration: 0.1, amplitude: 20.0}
